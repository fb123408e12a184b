"""The phases of a jump from its apex: descent, touchdown, and a braked or locked landing
until the robot is at rest (phases.py's Jump, or controlled.py's, hands the run over at the
apex). No ROS."""

from __future__ import annotations

import math

from jump_sim_pkg.core.outcome import Landing, Phase
from jump_sim_pkg.core.simulation import Diverged
from jump_sim_pkg.core.statics import ease_leg
from jump_sim_pkg.core.stepper import (CHUNK_STEPS, FINE_APPROACH_CONTACT_TIMES,
                                       FLIGHT_FINE_STOP_TIMES, TOUCHDOWN_DEPTH,
                                       steps_above_ground, watch_end)

# At rest after landing: every speed below this fraction of the lift-off speed ...
SETTLED_SPEED_FRACTION = 1e-4  # [-]
# ... for this long, in ground-contact time constants.
SETTLED_CONTACT_TIMES = 50.0  # [-]
# Braking gain after touchdown, in units of (force / lift-off speed): saturates at F nearly
# all the way down, then damps the last of the relative motion.
BRAKE_GAIN = 50.0  # [-]
# RK4 steps per time constant of the unsaturated brake while it slows the body (mid_braking):
# its error on an exponential decay is (h / tau)^5 / 120 a step, 1e-5 here.
BRAKE_TIME_STEPS = 4.0  # [-]
# While the brake's held stretches wait for the leg to rest (until_settled), it is looked at
# every this many steps, on a grid counted in steps as every check is (from the impact's end,
# and from a held stretch's).
HOLD_CHECK_STEPS = 32  # [-]


class LandingRun:
    """The phases of a run from its apex: descent, touchdown, and braked or locked until at
    rest (scaled units inside, SI in the outcome)."""

    def __init__(self, jump) -> None:
        """jump: the run's phases.Jump (or controlled.ControlledJump), at its apex."""
        self.sim, self.out, self.stepper = jump.sim, jump.out, jump.stepper
        self.v_liftoff = jump.v_liftoff  # [scaled] the speeds of "at rest" are fractions of it
        self.coarse_flight = jump.coarse_flight

    def descend(self) -> None:
        """Coarse RK4 steps down from the apex while touchdown is far; then fine Euler again
        (on the ground the stiff contact is what the fine steps resolve)."""
        sim = self.sim
        margin = FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop + sim.flight_dt
        coarse = self.coarse_flight
        # the stroke locked, the robot falls as one body: its touchdown is foreseen exactly
        while coarse and (left := sim.time_to_touchdown() - margin) > 0.0:
            self.stepper.flight_step(max(int(left / sim.timestep()), 1))
            if sim.ground_force() > 0.0:
                raise Diverged("the foot reached the ground within a call of flight steps")
        sim.use_flight_steps(False)
        if coarse:  # the stop and the actuator's hold again (see flight())
            sim.unlock_stroke()
            sim.push(True)

    def land(self, sim_brakes: bool = True) -> None:
        """From the apex down to touchdown, then braking (or locked) until at rest; with
        sim_brakes False (an outside controller's run) the stroke is left to the controller
        after touchdown, and only watched until at rest."""
        sim, out = self.sim, self.out
        self.descend()
        if sim.config.landing == Landing.LOCKED:
            self.lock_in_the_air()
        v_land = self.to_touchdown()
        self.stepper.enter(Phase.LANDING)
        # That step began with the foot on the ground (step_to_ground): its forces, computed
        # from its starting state, are the impact's first, and with a damped contact, whose
        # damper takes the full striking speed at once, its largest.
        self.peak_sample = None  # the state at the landing's largest leg load
        peak = self.peak_of(0.0)
        gain = 0.0
        if sim_brakes and sim.config.landing == Landing.BRAKE:
            # The actuator held the stroke extended at F in the air, and still presses F as the
            # leg strikes; through the impact the brake keeps F, then holds the body's weight
            # and damps what is left of the stroke's motion.
            gain = BRAKE_GAIN * sim.force / v_land
            sim.brake_stroke(gain, hold=sim.force)
        peak = self.until_settled(peak, gain)
        out.peak_leg_load_landing = peak * sim.scale.force
        out.landing_peak = self.peak_sample
        out.t_settled = self.stepper.seconds()
        self.stepper.enter(Phase.SETTLED)
        out.message = "jumped, landed and settled"

    def lock_in_the_air(self) -> None:
        """The stroke locked while still in the air, so that the whole robot strikes as one.
        descend() has just handed the stroke back to the stiff end stop and the actuator's
        hold; for half the fine stretch left before touchdown the stop settles under that
        hold, then the lock takes over from it."""
        sim = self.sim
        ring_out_end = sim.time() + 0.5 * FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop
        while sim.time() < ring_out_end and sim.time_to_touchdown() > sim.dt:
            self.stepper.step()
        sim.lock_stroke()
        sim.push(False)

    def to_touchdown(self) -> float:
        """Fine steps to the one that starts with the foot on the ground; out's touchdown time.
        The striking speed [scaled, > 0]."""
        sim = self.sim
        while True:
            far = steps_above_ground(sim)
            if far >= 2:
                self.stepper.advance(far)
                continue
            t_strike, v_strike = sim.time(), abs(sim.leg_speed())
            self.step_to_ground()
            if sim.ground_force() > 0.0:
                break
        self.out.t_touchdown = t_strike * sim.scale.time
        return max(v_strike, 1e-12)

    def step_to_ground(self) -> None:
        """One fine step, shortened if the foot would pass the ground within it: contact then
        starts at a step boundary, so the impact does not depend on where in a step it falls."""
        sim = self.sim
        z, v = sim.leg_height(), sim.leg_speed()
        # semi-implicit Euler, g = 1: after a step h the foot is at z + h (v - h). Aim just
        # below the ground, so the next step surely starts with the contact in place.
        z += TOUCHDOWN_DEPTH
        self.stepper.step_within(0.5 * (v + math.sqrt(v * v + 4.0 * z)) if z > 0.0 else 0.0)

    def peak_of(self, peak: float) -> float:
        """The larger of `peak` and the leg's load now [scaled]; where now's is larger, the
        state now is kept as the landing's peak (a trajectory's samples on their grid miss
        the impact, which is over within a fraction of a sample period)."""
        load = self.sim.leg_force()
        if load <= peak:
            return peak
        self.peak_sample = self.sim.sample(self.stepper.phase)
        return load

    def until_settled(self, peak: float, gain: float) -> float:
        """Every step through the impact, then chunks, until every speed has stayed below
        SETTLED_SPEED_FRACTION of the lift-off speed for SETTLED_CONTACT_TIMES; a braked
        landing (gain > 0) holds the body's weight after the impact. The peak leg load
        [scaled] of the landing."""
        sim, stepper = self.sim, self.stepper
        self.peak, self.quiet_since = peak, None
        self.rest_speed = SETTLED_SPEED_FRACTION * self.v_liftoff
        quiet_needed = SETTLED_CONTACT_TIMES * sim.time_scales.contact
        impact_end = watch_end(self.sim)
        while sim.time() < impact_end:  # every step read, in one loop
            stepper.watched_steps(math.ceil((impact_end - sim.time()) / sim.dt), self.look)
        if gain > 0.0:
            sim.brake_stroke(gain, hold=sim.m_body)
        # After the impact the load and the quiet are checked every CHUNK_STEPS steps,
        # on a grid counted from the impact's end, not wherever a chunk happens to end: a state
        # sample ends a chunk too, and t_settled would move with the sample rate (by 0.2 ms,
        # 200 steps, at l = 1 cm, between 1 kHz and no samples).
        # The brake's held stretches (mid_braking) wait for a check that finds the leg at rest
        # on the ground: the impact may leave it rebounding, and held in the air it would
        # drop when let go, and strike again.
        hold_pending = gain > 0.0
        while True:  # a check
            if (hold_pending and sim.leg_height() <= 0.0
                    and abs(sim.leg_speed()) < self.rest_speed):
                hold_pending = False
                self.peak = max(self.peak, self.mid_braking(gain))
            next_check = stepper.steps + (HOLD_CHECK_STEPS if hold_pending else CHUNK_STEPS)
            self.look()
            if self.quiet_since is not None and sim.time() - self.quiet_since >= quiet_needed:
                return self.peak
            while stepper.steps < next_check:  # in chunks that samples may cut
                stepper.advance(next_check - stepper.steps)

    def look(self) -> None:
        """After a step of the landing: its load's peak (peak_of), and since when every speed
        has stayed below that of rest."""
        sim = self.sim
        self.peak = self.peak_of(self.peak)
        if abs(sim.leg_speed()) < self.rest_speed and abs(sim.stroke_speed()) < self.rest_speed:
            if self.quiet_since is None:
                self.quiet_since = sim.time()
        else:
            self.quiet_since = None

    def mid_braking(self, gain: float) -> float:
        """RK4 with the leg held (as in mid_stroke) while the brake alone slows the body far
        from the lower end stop: until its speed is 1/e of rest's, or FINE_APPROACH_CONTACT_TIMES
        before the body could reach the stop; the fine steps then resume (and see the robot
        settle). gain: the brake's [scaled force per speed]. The peak leg load [scaled]."""
        sim = self.sim
        stroke_mass = sim.scaled.stroke_mass
        decel = (sim.force - sim.m_body) / stroke_mass  # the brake at its most [scaled]
        if sim.mid_stroke_dt <= 0.0 or decel <= 0.0:
            return 0.0
        approach = FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact
        # Closing faster than this, the brake (its weight's hold and the damping) gives its
        # most, F; slower, it is a damper alone, of time constant tau with the leg held.
        saturated_above = (sim.force - sim.m_body) / gain  # [scaled]
        tau = stroke_mass / gain  # [scaled]
        peak, held = 0.0, False
        while True:
            q, v = sim.stroke(), -sim.stroke_speed()  # v > 0: closing the stroke
            if v <= self.rest_speed:
                break
            # at constant deceleration until the brake lets go, then an exponential decay,
            # which RK4 follows at steps of a fraction of tau, to 1/e of rest's speed (the
            # stretches' last step falls short of their end by up to one)
            saturated = max(v - saturated_above, 0.0) / decel
            left, dt = saturated, sim.mid_stroke_dt
            if saturated < 2.0 * dt:
                left += tau * (math.log(min(v, saturated_above) / self.rest_speed) + 1.0)
                dt = min(dt, tau / BRAKE_TIME_STEPS)
            # the body slows: it reaches the stop later than at its speed now
            count = int(min(left, q / v - approach) / dt)
            if count < 2:
                break
            peak = max(peak, self.stepper.held_steps(count, dt))
            held = True
        if held:  # the brake carries less than when the leg was held: its contact eases
            ease_leg(sim)
            self.quiet_since = None  # the held stretch is not a quiet the fine steps saw
        return peak
