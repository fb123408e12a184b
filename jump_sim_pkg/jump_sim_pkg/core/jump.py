"""One simulated jump of a two-mass robot in MuJoCo: run, observe, measure. No ROS.

run_jump takes a JumpSimulation (simulation.py: the model, its named readouts and controls)
through the phases of a jump (_Jump: crouch, stroke and catch, flight to the apex, descent,
touchdown, brake, settle), which a Stepper (stepper.py) advances, and measures the outcome.

Every figure in a `JumpOutcome` is measured from MuJoCo's state (qpos, qvel, constraint and
actuator forces, the model's masses), never taken from the design equations. The design's
figures enter only the timestep policy and the time limits.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Optional

from jump_sim_pkg.core.outcome import (JumpOutcome, Landing, Phase, Sample, SimConfig,  # noqa: F401
                                       Status)
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.core.simulation import Diverged, JumpSimulation
from jump_sim_pkg.core.stepper import CHUNK_STEPS, MAX_STEPS, Cancelled, RunLimit, Stepper

# Crouched settling before the actuator starts, in ground-contact time constants.
SETTLE_CONTACT_TIMES = 60.0  # [-]
# At rest after landing: every speed below this fraction of the lift-off speed ...
SETTLED_SPEED_FRACTION = 1e-4  # [-]
# ... for this long, in ground-contact time constants.
SETTLED_CONTACT_TIMES = 50.0  # [-]
# The foot is brought this far below the ground by the step that ends at touchdown [l].
TOUCHDOWN_DEPTH = 1e-12  # [l]
# After touchdown (and after the actuator comes on) every step is watched for the peak
# load for this long, in time constants of the ground contact (or of the end stop, if
# longer); after that, at the end of each chunk of steps.
IMPACT_CONTACT_TIMES = 20.0  # [-]
# Braking gain after touchdown, in units of (force / lift-off speed): saturates at F nearly
# all the way down, then damps the last of the relative motion.
BRAKE_GAIN = 50.0  # [-]
# Highest rise a simulated robot may be able to reach, in leg lengths: J^ of about 1000 (the
# paper's example is 0.92). Higher, the landing alone outruns MAX_STEPS (J^ = 1e6 at 0.1 m
# took 13 s to reach it); such a design is refused at once.
MAX_RISE = 1000.0  # [l]
# The middle of the stroke is stepped coarsely with the leg held (simulation.MID_STROKE_STEPS).
# The fine steps resume, and the leg goes back to the contact alone, FINE_APPROACH_CONTACT_TIMES
# ground-contact time constants before the catch, so that the contact settles again before the
# stop strikes. The stroke's first steps (its largest load) and the catch are fine steps
# throughout.
FINE_APPROACH_CONTACT_TIMES = 40.0  # [-]
# Free flight is stepped with RK4 at a coarse timestep (simulation.FLIGHT_STEPS_PER_FALL_TIME),
# with fine steps after lift-off and before touchdown for this long, in end-stop time
# constants: the catch rings out before the step coarsens, and the stiff stop settles again
# before the foot lands.
FLIGHT_FINE_STOP_TIMES = 40.0  # [-]


def run_jump(robot: RobotSpec, config: SimConfig = SimConfig(),
             on_sample: Optional[Callable[[Sample], None]] = None,
             on_phase: Optional[Callable[[Sample], None]] = None,
             should_stop: Optional[Callable[[], bool]] = None,
             on_start: Optional[Callable[["JumpSimulation"], None]] = None) -> JumpOutcome:
    """Simulate one whole jump and measure it.

    on_sample gets the state every config.sample_period of sim time, on_phase at every phase
    change; should_stop is polled about every millisecond of wall time and cancels the run;
    on_start gets the simulation before the first step (to render from its model and data).
    Faults come back as an outcome with a status, never as an exception.
    """
    wall_start = time.perf_counter()
    try:
        sim = JumpSimulation(robot, config)
    except ValueError as error:
        return JumpOutcome(status=Status.REJECTED, message=str(error))
    outcome = JumpOutcome(status=Status.OK, message="", timestep=sim.dt * sim.scale.time,
                          flight_timestep=sim.flight_dt * sim.scale.time,
                          contact_stiffness=sim.contact_stiffness,
                          stop_stiffness=sim.stop_stiffness, damping_ratio=config.damping_ratio,
                          force_scale=config.force_scale, landing=config.landing)
    if on_start is not None:
        on_start(sim)
    try:
        jump = _Jump(sim, outcome, on_sample, on_phase, should_stop)
    except ValueError as error:
        outcome.status, outcome.message = Status.REJECTED, str(error)
        return outcome
    jump.run_to_end()
    outcome.wall_time = time.perf_counter() - wall_start
    return outcome


def _sim_time_limit(sim: JumpSimulation, outcome: JumpOutcome) -> float:
    """The run's limit of sim time [scaled], which the outcome reports in s; ValueError for a
    robot the simulation refuses up front (one that could rise too high, or whose shortest
    run would outrun MAX_STEPS)."""
    s, ts = sim.scale, sim.time_scales
    settle_time = SETTLE_CONTACT_TIMES * ts.contact
    # the height all the stroke's work could reach: an upper bound of h_max [l]
    h_bound = max(1.0, sim.force * sim.l_acc / (sim.m_body + sim.m_leg))
    if h_bound > MAX_RISE:
        raise ValueError(
            f"design: its stroke's work could lift it {h_bound * s.length:.3g} m, "
            f"{h_bound:.3g} leg lengths; the simulation takes robots up to {MAX_RISE:g} "
            f"(its step budget holds their flight and landing)")
    if sim.config.max_sim_time > 0.0:
        t_end = sim.config.max_sim_time / s.time
    else:  # generous: the stroke, the highest flight, settling
        t_end = settle_time + 20.0 * ts.stroke + 4.0 * math.sqrt(2.0 * h_bound) + 10.0
    outcome.max_sim_time = t_end * s.time
    # Refuse up front what could not finish within MAX_STEPS even on its shortest path.
    shortest = ((settle_time + ts.stroke + SETTLED_CONTACT_TIMES * ts.contact) / sim.dt
                + 2.0 * math.sqrt(2.0 * h_bound) / sim.flight_dt
                if sim.config.max_sim_time <= 0.0 else 0.0)
    if shortest > MAX_STEPS:
        raise ValueError(f"timestep: a jump that may rise {h_bound * s.length:.3g} m in steps "
                         f"of {sim.dt * s.time:.3g} s would take more than {MAX_STEPS} steps")
    return t_end


def _watch_end(sim: JumpSimulation) -> float:
    """[scaled] sim time until which every step is watched for a load's peak, from now:
    IMPACT_CONTACT_TIMES of the slower of ground contact and end stop."""
    ts = sim.time_scales
    return sim.time() + IMPACT_CONTACT_TIMES * max(ts.contact, ts.stop)


class _Jump:
    """The phases of one run (scaled units inside, SI in the outcome): what the robot does,
    told to the Stepper that advances it, seen through the simulation's named readouts."""

    def __init__(self, sim: JumpSimulation, outcome: JumpOutcome, on_sample, on_phase,
                 should_stop) -> None:
        self.sim = sim
        self.out = outcome
        self.stepper = Stepper(sim, outcome, _sim_time_limit(sim, outcome), on_sample,
                               on_phase, should_stop)
        self.settle_time = SETTLE_CONTACT_TIMES * sim.time_scales.contact
        self.coarse_flight = False  # flight() went over to the coarse steps

    def run_to_end(self) -> None:
        """run(), with a cancel and a divergence made outcomes, and the run's last phase event
        and step counts whatever ended it."""
        stepper, out = self.stepper, self.out
        try:
            self.run()
        except Cancelled:
            out.status = Status.CANCELLED
            out.message = "cancelled during " + stepper.phase.name.lower()
        except Diverged as error:
            out.status = Status.DIVERGED
            out.message = f"simulation diverged during {stepper.phase.name.lower()}: {error}"
        if stepper.phase != Phase.SETTLED:  # every run's last phase event says that it is over
            stepper.paced = False  # and goes out at once, however the run ended
            stepper.enter(Phase.ENDED)
        stepper.count_phase_steps()
        out.steps = stepper.steps
        out.flight_steps = stepper.flight_steps
        out.sim_time = stepper.seconds()

    def run(self) -> None:
        try:
            self.crouch()
            if not self.stroke():
                return
            self.flight()
            if self.sim.config.landing == Landing.NONE:
                self.stepper.enter(Phase.SETTLED)
                self.out.message = "jumped; landing not simulated"
                return
            _Landing(self).land()
        except RunLimit:
            stepper = self.stepper
            spent = f"{stepper.seconds():.4g} s of sim time ({stepper.steps} steps)"
            if stepper.phase in (Phase.CROUCHED, Phase.STROKE):
                self.out.status = Status.NO_JUMP
                self.out.message = f"the robot never left the ground within {spent}"
            else:
                self.out.status = Status.TIMEOUT
                self.out.message = (f"run limit reached during {stepper.phase.name.lower()} "
                                    f"at {spent}")

    def crouch(self) -> None:
        sim = self.sim
        self.stepper.enter(Phase.CROUCHED)
        sim.push(False)
        while sim.time() < self.settle_time:
            self.stepper.advance(math.ceil((self.settle_time - sim.time()) / sim.dt))
        sim.check_finite()

    # --- the stroke ------------------------------------------------------------------------

    def stroke(self) -> bool:
        """Actuator on until the body reaches the end stop, then on to lift-off; False if it
        never moves."""
        sim, out = self.sim, self.out
        scale = sim.scale
        if sim.force <= sim.m_body:  # cannot even lift its own body: nothing will move
            out.status = Status.NO_JUMP
            out.message = (f"actuator force {sim.force * scale.force:.4g} N does not exceed the "
                           f"body's weight {sim.m_body * scale.force:.4g} N: no stroke, no jump")
            self.stepper.enter(Phase.SETTLED)
            return False
        sim.push(True)
        if sim.robot.has_foot:  # the body leaves its lower stop (GroundContact.crouched_solref)
            sim.set_contact(stroke_held=False)
        out.t_stroke_start = self.stepper.seconds()
        self.stepper.enter(Phase.STROKE)
        peak = self.to_catch()
        # The stroke is over: the actuator stops pushing; the end stop pulls the leg up.
        sim.push(False)
        if sim.robot.has_foot:
            sim.set_contact(stroke_held=True)
        peak = self.to_liftoff(peak)
        out.peak_leg_load_stroke = peak * scale.force
        # In flight the actuator holds the stroke extended against the end stop (internal force).
        sim.push(True)
        self.stepper.enter(Phase.FLIGHT)
        return True

    def to_catch(self) -> float:
        """The push, until the stroke reaches its end stop; out's stroke-end speed and catch
        time, interpolated to where the stroke reached l_acc. The peak leg load [scaled]."""
        sim, out, stepper = self.sim, self.out, self.stepper
        peak = 0.0
        # Relative acceleration of the stroke is at most F over the reduced mass (+ g margin).
        accel = sim.force / sim.scaled.reduced_mass + 1.0
        # The ground takes the actuator's force as a step, and its first step carries the
        # stroke's largest load (11 % over the steady one at 2 m, m^ = 20, J^ = 0.05): watched
        # step by step, as the landing's impact is. Read only at the ends of chunks, which
        # samples cut too, the reported peak moved with the sample rate.
        transient_end = _watch_end(self.sim)
        stroke_accel = sim.force / sim.m_body - 1.0  # relative, with the leg standing [scaled]
        if sim.mid_stroke_dt > 0.0:
            peak = self.mid_stroke(transient_end)
            transient_end = _watch_end(self.sim)  # the contact takes the load back, step by step
        while True:
            # Chunks in C while the stop is surely out of reach (half the distance left, at the
            # largest possible acceleration); the last steps before the catch one by one.
            gap, v = 0.5 * (sim.l_acc - sim.stroke()), abs(sim.stroke_speed())
            reach = (math.sqrt(v * v + 2.0 * accel * gap) - v) / accel if gap > 0.0 else 0.0
            chunk = (stepper.chunk_size(int(reach / sim.dt)) if sim.time() >= transient_end
                     else 1)
            if chunk >= 2:
                stepper.step(chunk)
                peak = max(peak, sim.leg_force())
                continue
            q_prev, v_prev, t_prev = sim.stroke(), sim.body_speed(), sim.time()
            self.step_to_stop(stroke_accel)
            peak = max(peak, sim.leg_force())
            q, v_body = sim.stroke(), sim.body_speed()
            if q >= sim.l_acc:
                frac = (sim.l_acc - q_prev) / (q - q_prev) if q > q_prev else 1.0
                out.v_stroke_end = (v_prev + frac * (v_body - v_prev)) * sim.scale.velocity
                out.t_catch = (t_prev + frac * (sim.time() - t_prev)) * sim.scale.time
                return peak

    def to_liftoff(self, peak: float) -> float:
        """From the catch to the step that leaves the ground; out's lift-off time and speed,
        and e_los. The peak leg load [scaled] so far."""
        sim, out = self.sim, self.out
        # A step's constraint forces are those of the state it starts from: the first step
        # whose ground force is zero starts at the lift-off, so the CoM is read there. Read
        # after that step, gravity alone had slowed it by g dt (0.13 % of v at 2 m, J^ 0.05).
        while True:
            (z_com, v_com), t_start = sim.com(), self.stepper.seconds()
            self.stepper.step()
            peak = max(peak, sim.leg_force())
            if not (sim.ground_force() > 0.0 or sim.leg_speed() <= 0.0):
                break
        out.t_liftoff = t_start
        out.v_liftoff = v_com * sim.scale.velocity
        out.e_los = out.v_liftoff / out.v_stroke_end
        self.z_liftoff = z_com
        self.v_liftoff = v_com
        return peak

    def mid_stroke(self, transient_end: float) -> float:
        """Fine steps until transient_end, then RK4 with the leg held (MID_STROKE_STEPS) until
        the catch is FINE_APPROACH_CONTACT_TIMES away; the peak leg load [scaled] on the way."""
        sim = self.sim
        accel = sim.force / sim.m_body - 1.0  # of the stroke with the leg held; > 0 here
        approach = FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact

        def time_left() -> float:
            """[scaled] until the catch at the held stroke's acceleration, less the approach"""
            gap, v = sim.l_acc - sim.stroke(), sim.stroke_speed()
            return (math.sqrt(v * v + 2.0 * accel * max(gap, 0.0)) - v) / accel - approach

        peak = 0.0
        # A stroke shorter than its transient and the approach: to_catch() takes it there.
        while sim.time() < transient_end:
            if time_left() <= 0.0:
                return peak
            self.stepper.step()
            peak = max(peak, sim.leg_force())
        return max(peak, self.stepper.held_steps(int(time_left() / sim.mid_stroke_dt)))

    def step_to_stop(self, accel: float) -> None:
        """One fine step, shortened if the stroke would pass its end stop within it: the stop
        then strikes from a step boundary, and the CoM, which the ground still accelerates
        until the stop catches the leg, is not carried past the catch by up to a step (its
        velocity at lift-off moved by up to 0.017 % with where the step grid fell)."""
        sim = self.sim
        gap = sim.l_acc + TOUCHDOWN_DEPTH - sim.stroke()
        v = sim.stroke_speed()
        # semi-implicit Euler at the stroke's relative acceleration: after a step h the stroke
        # has moved h (v + h accel)
        self.stepper.step_within((math.sqrt(v * v + 4.0 * accel * gap) - v) / (2.0 * accel)
                                 if gap > 0.0 and accel > 0.0 else 0.0)

    # --- flight ----------------------------------------------------------------------------

    def flight(self) -> None:
        """Until the apex of the CoM, interpolated between the two steps that bracket it.

        Fine steps while the catch rings out, then coarse ones (FLIGHT_STEPS_PER_FALL_TIME),
        all RK4: off the ground only gravity moves the CoM, and RK4 follows its parabola
        exactly, where semi-implicit Euler's position lags by g dt t / 2 (-0.027 % of h_max
        over the fine stretch at 2 m, J^ 0.05).
        """
        sim, out = self.sim, self.out
        sim.use_fine_rk4()
        if sim.config.landing != Landing.NONE:
            sim.set_contact(stroke_held=sim.config.landing == Landing.LOCKED)
        coarse_from = sim.time() + FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop
        coarse = False
        z, v = sim.com()
        while True:
            if not coarse and sim.time() >= coarse_from:
                sim.use_flight_steps(True)
                # The coarse steps cannot resolve the stiff end stop (MuJoCo holds its time
                # constant at >= 2 steps): held against it at F, the stroke would sink into
                # the soft stop, and the stiff stop of the fine steps after it would fling the
                # body off it (0.1 m, J^ = 0.05, m^ = 20: the landing load 31 or 43 N where it
                # is 32.6 N with fine flight steps); released, the body would drift off the
                # stop. So in coarse flight the stroke is locked at full extension, unloaded;
                # the CoM moves the same (internal forces), and descend() hands the stroke
                # back to the stop and the actuator's hold.
                sim.push(False)
                sim.lock_stroke(sim.l_acc)
                coarse = self.coarse_flight = True
            dt = sim.timestep()
            z_prev, v_prev = z, v
            if coarse:
                self.stepper.flight_step()
            else:
                self.stepper.step()
            z, v = sim.com()
            if sim.ground_force() > 0.0:
                raise Diverged("the foot touched the ground again before the apex")
            if v <= 0.0:
                frac = v_prev / (v_prev - v)  # velocity is linear in time in free flight
                t_apex = sim.time() - dt + frac * dt
                z_apex = z_prev + 0.5 * v_prev * frac * dt  # area under the velocity line
                out.t_apex = t_apex * sim.scale.time
                out.h_max = (z_apex - self.z_liftoff) * sim.scale.length
                return



class _Landing:
    """The phases of a run from its apex: descent, touchdown, and braked or locked until at
    rest (scaled units inside, SI in the outcome)."""

    def __init__(self, jump: _Jump) -> None:
        self.sim, self.out, self.stepper = jump.sim, jump.out, jump.stepper
        self.v_liftoff = jump.v_liftoff  # [scaled] the speeds of "at rest" are fractions of it
        self.coarse_flight = jump.coarse_flight

    def descend(self) -> None:
        """Coarse RK4 steps down from the apex while touchdown is far; then fine Euler again
        (on the ground the stiff contact is what the fine steps resolve)."""
        sim = self.sim
        margin = FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop + sim.flight_dt
        coarse = self.coarse_flight
        while coarse and sim.time_to_touchdown() > margin:
            self.stepper.flight_step()
            if sim.ground_force() > 0.0:
                raise Diverged("the foot reached the ground within one flight step")
        sim.use_flight_steps(False)
        if coarse:  # the stop and the actuator's hold again (see flight())
            sim.unlock_stroke()
            sim.push(True)

    def land(self) -> None:
        """From the apex down to touchdown, then braking (or locked) until at rest."""
        sim, out = self.sim, self.out
        self.descend()
        if sim.config.landing == Landing.LOCKED:
            self.lock_in_the_air()
        v_land = self.to_touchdown()
        # That step began with the foot on the ground (step_to_ground): its forces, computed
        # from its starting state, are the impact's first, and with a damped contact, whose
        # damper takes the full striking speed at once, its largest.
        peak = sim.leg_force()
        self.stepper.enter(Phase.LANDING)
        gain = 0.0
        if sim.config.landing == Landing.BRAKE:
            # The actuator held the stroke extended at F in the air, and still presses F as the
            # leg strikes; through the impact the brake keeps F, then holds the body's weight
            # and damps what is left of the stroke's motion.
            gain = BRAKE_GAIN * sim.force / v_land
            sim.brake_stroke(gain, hold=sim.force)
        peak = self.until_settled(peak, gain)
        out.peak_leg_load_landing = peak * sim.scale.force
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

    def until_settled(self, peak: float, gain: float) -> float:
        """Every step through the impact, then chunks, until every speed has stayed below
        SETTLED_SPEED_FRACTION of the lift-off speed for SETTLED_CONTACT_TIMES; a braked
        landing (gain > 0) holds the body's weight after the impact. The peak leg load
        [scaled] of the landing."""
        sim, stepper = self.sim, self.stepper
        limit = SETTLED_SPEED_FRACTION * self.v_liftoff
        quiet_needed = SETTLED_CONTACT_TIMES * sim.time_scales.contact
        impact_end = _watch_end(self.sim)
        quiet_since = None
        # After the impact the load and the quiet are checked every CHUNK_STEPS steps,
        # on a grid counted from the impact's end, not wherever a chunk happens to end: a state
        # sample ends a chunk too, and t_settled would move with the sample rate (by 0.2 ms,
        # 200 steps, at l = 1 cm, between 1 kHz and no samples).
        next_check = None  # [steps]
        while True:
            if sim.time() < impact_end:
                stepper.step()
            else:
                if next_check is None:
                    if gain > 0.0:
                        sim.brake_stroke(gain, hold=sim.m_body)
                        peak = max(peak, self.mid_braking())
                    next_check = stepper.steps + CHUNK_STEPS
                stepper.advance(next_check - stepper.steps)
                if stepper.steps < next_check:  # the chunk ended at a sample
                    continue
                next_check += CHUNK_STEPS
            peak = max(peak, sim.leg_force())
            if abs(sim.leg_speed()) < limit and abs(sim.stroke_speed()) < limit:
                quiet_since = sim.time() if quiet_since is None else quiet_since
                if sim.time() - quiet_since >= quiet_needed:
                    return peak
            else:
                quiet_since = None

    def mid_braking(self) -> float:
        """RK4 with the leg held (as in mid_stroke) while the braked body is far from stopping
        and from the lower end stop: FINE_APPROACH_CONTACT_TIMES before either, the fine steps
        resume. The peak leg load [scaled] on the way."""
        sim = self.sim
        if sim.mid_stroke_dt <= 0.0:
            return 0.0
        decel = sim.force / sim.m_body - 1.0  # the brake's most, against gravity [scaled]
        q, v = sim.stroke(), -sim.stroke_speed()  # v > 0: closing the stroke
        if decel <= 0.0 or v <= 0.0:
            return 0.0
        # the soonest the body may stop (the brake at its most) or reach the lower end stop
        # (the brake holds at least its weight: no faster than it moves now)
        end = min(v / decel, q / v)
        end -= FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact
        return self.stepper.held_steps(int(end / sim.mid_stroke_dt))
