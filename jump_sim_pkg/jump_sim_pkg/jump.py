"""One simulated jump of a two-mass robot in MuJoCo: run, observe, measure. No ROS.

run_jump drives a JumpSimulation (simulation.py: the model, its readouts and controls)
through the phases of a jump with the phase machine _Runner, and measures the outcome.

Every figure in a `JumpOutcome` is measured from MuJoCo's state (qpos, qvel, constraint and
actuator forces, the model's masses), never taken from the design equations. The design's
figures enter only the timestep policy and the time limits.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Optional

import mujoco

from jump_sim_pkg.outcome import (JumpOutcome, Landing, Phase, Sample, SimConfig,  # noqa: F401
                                  Status)
from jump_sim_pkg.robot import RobotSpec
from jump_sim_pkg.simulation import Diverged, JumpSimulation

# Crouched settling before the actuator starts, in ground-contact time constants.
SETTLE_CONTACT_TIMES = 60.0  # [-]
# At rest after landing: every speed below this fraction of the lift-off speed ...
SETTLED_SPEED_FRACTION = 1e-4  # [-]
# ... for this long, in ground-contact time constants.
SETTLED_CONTACT_TIMES = 50.0  # [-]
# The foot is brought this far below the ground by the step that ends at touchdown [l].
TOUCHDOWN_DEPTH = 1e-12  # [l]
# Steps taken in C between state samples while no event is near, at most [-]; also how often
# the periodic checks run (divergence, cancel, real-time pacing, run limits): every CHUNK_STEPS
# steps, or every CHUNK_STEPS fine steps' worth of sim time, whichever comes first (a coarse
# flight step is a hundredth of sqrt(l/g): 256 of them would leave a whole flight unpaced).
CHUNK_STEPS = 256  # [-]
# After touchdown (and after the actuator comes on) every step is watched for the peak
# load for this long, in time constants of the ground contact (or of the end stop, if
# longer); after that, at the end of each chunk of steps.
IMPACT_CONTACT_TIMES = 20.0  # [-]
# Braking gain after touchdown, in units of (force / lift-off speed): saturates at F nearly
# all the way down, then damps the last of the relative motion.
BRAKE_GAIN = 50.0  # [-]
# Most steps one run may take: a robot whose time scales need more is refused rather than
# left to run for hours.
MAX_STEPS = 5_000_000  # [-]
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
# A paced run sleeps at most this long at a time before it asks whether to stop [s].
PACE_SLICE = 0.05  # [s]
# A run whose phase lasts longer than this in wall time sends its phase event again [s].
HEARTBEAT_PERIOD = 1.0  # [s]
# Free flight is stepped with RK4 at a coarse timestep (simulation.FLIGHT_STEPS_PER_FALL_TIME),
# with fine steps after lift-off and before touchdown for this long, in end-stop time
# constants: the catch rings out before the step coarsens, and the stiff stop settles again
# before the foot lands.
FLIGHT_FINE_STOP_TIMES = 40.0  # [-]


class Cancelled(Exception):
    """Raised inside a run when its should_stop callback answers True."""


class _Timeout(Exception):
    pass


class _Pacer:
    """Holds a run to real_time_factor x wall-clock time (0 = free running).

    It sleeps in slices of at most PACE_SLICE and asks should_stop between them, so a slow
    run stays cancellable however long one step is held."""

    def __init__(self, factor: float, time_unit: float,
                 should_stop: Optional[Callable[[], bool]] = None,
                 on_slice: Optional[Callable[[], None]] = None) -> None:
        self.factor = factor
        self.time_unit = time_unit
        self.should_stop = should_stop
        self.on_slice = on_slice  # called after each slice of sleep
        self.start = time.perf_counter()

    def wait(self, sim_time: float) -> None:
        if self.factor <= 0.0:
            return
        due = self.start + sim_time * self.time_unit / self.factor
        while True:
            ahead = due - time.perf_counter()
            if ahead <= 0.0:
                return
            time.sleep(min(ahead, PACE_SLICE))
            if self.should_stop is not None and self.should_stop():
                raise Cancelled()
            if self.on_slice is not None:
                self.on_slice()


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
        runner = _Runner(sim, outcome, on_sample, on_phase, should_stop)
    except ValueError as error:
        outcome.status, outcome.message = Status.REJECTED, str(error)
        return outcome
    try:
        runner.run()
    except Cancelled:
        outcome.status, outcome.message = Status.CANCELLED, "cancelled during " + runner.phase.name.lower()
    except Diverged as error:
        outcome.status = Status.DIVERGED
        outcome.message = f"simulation diverged during {runner.phase.name.lower()}: {error}"
    if runner.phase != Phase.SETTLED:  # every run's last phase event says that it is over
        runner.paced = False  # and goes out at once, however the run ended
        runner.enter(Phase.ENDED)
    runner.count_phase_steps()
    outcome.steps = runner.steps
    outcome.flight_steps = runner.flight_steps
    outcome.sim_time = runner.seconds()
    outcome.wall_time = time.perf_counter() - wall_start
    return outcome


class _Runner:
    """The phase machine of one run (scaled units inside, SI in the outcome)."""

    def __init__(self, sim: JumpSimulation, outcome: JumpOutcome, on_sample, on_phase,
                 should_stop) -> None:
        self.sim = sim
        # MuJoCo's model, data and options, held for the step loop
        self._model, self._data, self._opt = sim.model, sim.data, sim.model.opt
        self.out = outcome
        self.on_sample = on_sample
        self.on_phase = on_phase
        self.should_stop = should_stop
        self.phase = Phase.CROUCHED
        self.steps = 0
        self.flight_steps = 0
        self.coarse_flight = False  # flight() went over to the coarse steps
        self.phase_started_at = 0  # [steps] when the current phase began
        self.next_housekeeping = 0  # [steps]
        self.next_housekeeping_time = 0.0  # [scaled sim time]
        s = sim.scale
        self.sample_dt = sim.config.sample_period / s.time if sim.config.sample_period > 0 else math.inf
        self.next_sample = 0.0
        # Paced runs wait for the wall clock at each sample and phase event, not only at the
        # periodic checks: those come every ~20 ms of sim time, and the samples in between
        # would go out in a burst that a reader of depth 5 mostly drops.
        self.pacer = _Pacer(sim.config.real_time_factor, s.time, should_stop, self.heartbeat)
        self.last_event = time.perf_counter()  # [s] wall time of the last phase event
        self.paced = sim.config.real_time_factor > 0.0
        self.next_poll = time.perf_counter()
        ts = sim.time_scales
        self.settle_time = SETTLE_CONTACT_TIMES * ts.contact
        # the height all the stroke's work could reach: an upper bound of h_max [l]
        h_bound = max(1.0, sim.force * sim.l_acc / (sim.m_body + sim.m_leg))
        if h_bound > MAX_RISE:
            raise ValueError(
                f"design: its stroke's work could lift it {h_bound * s.length:.3g} m, "
                f"{h_bound:.3g} leg lengths; the simulation takes robots up to {MAX_RISE:g} "
                f"(its step budget holds their flight and landing)")
        if sim.config.max_sim_time > 0.0:
            self.t_end = sim.config.max_sim_time / s.time
        else:  # generous: the stroke, the highest flight, settling
            self.t_end = self.settle_time + 20.0 * ts.stroke + 4.0 * math.sqrt(2.0 * h_bound) + 10.0
        outcome.max_sim_time = self.t_end * s.time
        # Refuse up front what could not finish within MAX_STEPS even on its shortest path.
        shortest = ((self.settle_time + ts.stroke + SETTLED_CONTACT_TIMES * ts.contact) / sim.dt
                    + 2.0 * math.sqrt(2.0 * h_bound) / sim.flight_dt
                    if sim.config.max_sim_time <= 0.0 else 0.0)
        if shortest > MAX_STEPS:
            raise ValueError(f"timestep: a jump that may rise {h_bound * s.length:.3g} m in steps "
                             f"of {sim.dt * s.time:.3g} s would take more than {MAX_STEPS} steps")

    # --- stepping ---------------------------------------------------------------------------

    def step(self, steps: int = 1) -> None:
        """`steps` steps in one C call (which releases the GIL); then the state sample if one
        fell due, and the periodic checks if they did."""
        mujoco.mj_step(self._model, self._data, nstep=steps)
        self.steps += steps
        now = self._data.time
        if now >= self.next_sample:
            # the next period on, or now: a step longer than the period (mid-stroke) does not
            # leave the schedule behind, to catch up later in a burst
            self.next_sample = max(self.next_sample + self.sample_dt, now)
            if self.on_sample is not None:
                if self.paced:  # no sample before its wall-clock time
                    self.pacer.wait(now)
                self.on_sample(self.sim.sample(self.phase))
        if self.steps >= self.next_housekeeping or now >= self.next_housekeeping_time:
            self.housekeeping()

    def chunk_size(self, most: int) -> int:
        """How many steps may go in one C call: at most `most` and CHUNK_STEPS, ending with the
        step that reaches the next state sample, at least one."""
        chunk = min(most, CHUNK_STEPS)
        if self.next_sample < math.inf:
            chunk = min(chunk, math.ceil((self.next_sample - self._data.time)
                                         / self._opt.timestep))
        return max(chunk, 1)

    def advance(self, most: int) -> None:
        """Up to `most` steps with nothing to watch, in one C call where it can."""
        self.step(self.chunk_size(most))

    def heartbeat(self) -> None:
        """The current phase again, when none has gone out for HEARTBEAT_PERIOD of wall time:
        a watcher can tell a slow run from a dead one."""
        if self.on_phase is not None and time.perf_counter() - self.last_event >= HEARTBEAT_PERIOD:
            self.last_event = time.perf_counter()
            self.emit(self.on_phase)

    def housekeeping(self) -> None:
        self.heartbeat()
        self.next_housekeeping = self.steps + CHUNK_STEPS
        self.next_housekeeping_time = self._data.time + CHUNK_STEPS * self.sim.dt
        self.sim.check_finite()
        self.pacer.wait(self.sim.data.time)
        if self.should_stop is not None and time.perf_counter() >= self.next_poll:
            self.next_poll = time.perf_counter() + 1e-3
            if self.should_stop():
                raise Cancelled()
        if self.sim.data.time > self.t_end or self.steps > MAX_STEPS:
            raise _Timeout()

    def emit(self, callback) -> None:
        if callback is not None:
            callback(self.sim.sample(self.phase))

    def enter(self, phase: Phase) -> None:
        self.count_phase_steps()
        self.phase = phase
        if self.paced:
            self.pacer.wait(self._data.time)
        self.emit(self.on_phase)
        self.last_event = time.perf_counter()

    def count_phase_steps(self) -> None:
        """Add the steps since the last phase change to the phase they were taken in."""
        name = self.phase.name
        self.out.steps_by_phase[name] = (self.out.steps_by_phase.get(name, 0)
                                         + self.steps - self.phase_started_at)
        self.phase_started_at = self.steps

    def seconds(self) -> float:
        return self.sim.data.time * self.sim.scale.time

    def watch_end(self) -> float:
        """[scaled] sim time until which every step is watched for a load's peak, from now:
        IMPACT_CONTACT_TIMES of the slower of ground contact and end stop."""
        ts = self.sim.time_scales
        return self._data.time + IMPACT_CONTACT_TIMES * max(ts.contact, ts.stop)

    # --- the phases -------------------------------------------------------------------------

    def run(self) -> None:
        try:
            self.crouch()
            if not self.stroke():
                return
            self.flight()
            if self.sim.config.landing == Landing.NONE:
                self.enter(Phase.SETTLED)
                self.out.message = "jumped; landing not simulated"
                return
            self.land()
        except _Timeout:
            spent = f"{self.seconds():.4g} s of sim time ({self.steps} steps)"
            if self.phase in (Phase.CROUCHED, Phase.STROKE):
                self.out.status = Status.NO_JUMP
                self.out.message = f"the robot never left the ground within {spent}"
            else:
                self.out.status = Status.TIMEOUT
                self.out.message = f"run limit reached during {self.phase.name.lower()} at {spent}"

    def crouch(self) -> None:
        sim = self.sim
        self.enter(Phase.CROUCHED)
        sim.push(False)
        while sim.data.time < self.settle_time:
            self.advance(math.ceil((self.settle_time - sim.data.time) / sim.dt))
        sim.check_finite()

    def stroke(self) -> bool:
        """Actuator on until the body reaches the end stop; False if it never does."""
        sim, out = self.sim, self.out
        scale = sim.scale
        if sim.force <= sim.m_body:  # cannot even lift its own body: nothing will move
            out.status = Status.NO_JUMP
            out.message = (f"actuator force {sim.force * scale.force:.4g} N does not exceed the "
                           f"body's weight {sim.m_body * scale.force:.4g} N: no stroke, no jump")
            self.enter(Phase.SETTLED)
            return False
        sim.push(True)
        if sim.robot.has_foot:  # the body leaves its lower stop (GroundContact.crouched_solref)
            sim.set_contact(stroke_held=False)
        out.t_stroke_start = self.seconds()
        self.enter(Phase.STROKE)
        qpos, qvel = sim.qpos, sim.qvel
        peak = 0.0
        # Relative acceleration of the stroke is at most F over the reduced mass (+ g margin).
        accel = sim.force / sim.scaled.reduced_mass + 1.0
        # The ground takes the actuator's force as a step, and its first step carries the
        # stroke's largest load (11 % over the steady one at 2 m, m^ = 20, J^ = 0.05): watched
        # step by step, as the landing's impact is. Read only at the ends of chunks, which
        # samples cut too, the reported peak moved with the sample rate.
        transient_end = self.watch_end()
        stroke_accel = sim.force / sim.m_body - 1.0  # relative, with the leg standing [scaled]
        if sim.mid_stroke_dt > 0.0:
            peak = self.mid_stroke(transient_end)
            transient_end = self.watch_end()  # the contact takes the load back, step by step
        while True:
            # Chunks in C while the stop is surely out of reach (half the distance left, at the
            # largest possible acceleration); the last steps before the catch one by one.
            gap, v = 0.5 * (sim.l_acc - qpos[sim.stroke_q]), abs(qvel[sim.stroke_v])
            reach = (math.sqrt(v * v + 2.0 * accel * gap) - v) / accel if gap > 0.0 else 0.0
            chunk = (self.chunk_size(int(reach / sim.dt)) if sim.data.time >= transient_end
                     else 1)
            if chunk >= 2:
                self.step(chunk)
                peak = max(peak, sim.leg_force())
                continue
            q_prev, v_prev = qpos[sim.stroke_q], qvel[sim.leg_v] + qvel[sim.stroke_v]
            t_prev = sim.data.time
            self.step_to_stop(stroke_accel)
            peak = max(peak, sim.leg_force())
            q = qpos[sim.stroke_q]
            v_body = qvel[sim.leg_v] + qvel[sim.stroke_v]
            if q >= sim.l_acc:
                frac = (sim.l_acc - q_prev) / (q - q_prev) if q > q_prev else 1.0
                out.v_stroke_end = (v_prev + frac * (v_body - v_prev)) * scale.velocity
                out.t_catch = (t_prev + frac * (sim.data.time - t_prev)) * scale.time
                break
        # The stroke is over: the actuator stops pushing; the end stop pulls the leg up.
        sim.push(False)
        if sim.robot.has_foot:
            sim.set_contact(stroke_held=True)
        # A step's constraint forces are those of the state it starts from: the first step
        # whose ground force is zero starts at the lift-off, so the CoM is read there. Read
        # after that step, gravity alone had slowed it by g dt (0.13 % of v at 2 m, J^ 0.05).
        while True:
            (z_com, v_com), t_start = sim.com(), self.seconds()
            self.step()
            peak = max(peak, sim.leg_force())
            if not (self.sim.ground_force() > 0.0 or qvel[sim.leg_v] <= 0.0):
                break
        out.t_liftoff = t_start
        out.v_liftoff = v_com * scale.velocity
        out.e_los = out.v_liftoff / out.v_stroke_end
        out.peak_leg_load_stroke = peak * scale.force
        self.z_liftoff = z_com
        self.v_liftoff = v_com
        # In flight the actuator holds the stroke extended against the end stop (internal force).
        sim.push(True)
        self.enter(Phase.FLIGHT)
        return True

    def mid_stroke(self, transient_end: float) -> float:
        """Fine steps until transient_end, then RK4 with the leg held (MID_STROKE_STEPS) until
        the catch is FINE_APPROACH_CONTACT_TIMES away; the peak leg load [scaled] on the way."""
        sim = self.sim
        qpos, qvel = sim.qpos, sim.qvel
        accel = sim.force / sim.m_body - 1.0  # of the stroke with the leg held; > 0 here
        approach = FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact

        def time_left() -> float:
            """[scaled] until the catch at the held stroke's acceleration, less the approach"""
            gap, v = sim.l_acc - qpos[sim.stroke_q], qvel[sim.stroke_v]
            return (math.sqrt(v * v + 2.0 * accel * max(gap, 0.0)) - v) / accel - approach

        peak = 0.0
        # A stroke shorter than its transient and the approach: stroke() takes it to the catch.
        while sim.data.time < transient_end:
            if time_left() <= 0.0:
                return peak
            self.step()
            peak = max(peak, sim.leg_force())
        return max(peak, self.held_steps(int(time_left() / sim.mid_stroke_dt)))

    def held_steps(self, count: int) -> float:
        """`count` RK4 steps of mid_stroke_dt with the leg held (none if fewer than 2), in
        chunks that samples may cut: the count is fixed before, so what the run measures does
        not depend on the sample rate. The peak leg load [scaled] on the way."""
        sim = self.sim
        peak = 0.0
        if count < 2:
            return peak
        sim.hold_leg()
        end = self.steps + count
        while self.steps < end:
            self.step(self.chunk_size(end - self.steps))
            peak = max(peak, sim.leg_force())
        sim.release_leg()
        return peak

    def mid_braking(self) -> float:
        """RK4 with the leg held (as in mid_stroke) while the braked body is far from stopping
        and from the lower end stop: FINE_APPROACH_CONTACT_TIMES before either, the fine steps
        resume. The peak leg load [scaled] on the way."""
        sim = self.sim
        if sim.mid_stroke_dt <= 0.0:
            return 0.0
        decel = sim.force / sim.m_body - 1.0  # the brake's most, against gravity [scaled]
        q, v = sim.qpos[sim.stroke_q], -sim.qvel[sim.stroke_v]  # v > 0: closing the stroke
        if decel <= 0.0 or v <= 0.0:
            return 0.0
        # the soonest the body may stop (the brake at its most) or reach the lower end stop
        # (the brake holds at least its weight: no faster than it moves now)
        end = min(v / decel, q / v)
        end -= FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact
        return self.held_steps(int(end / sim.mid_stroke_dt))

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
        coarse_from = sim.data.time + FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop
        coarse = False
        opt = self._opt
        z, v = sim.com()
        while True:
            if not coarse and sim.data.time >= coarse_from:
                sim.use_flight_steps(True)
                # The coarse steps cannot resolve the stiff end stop (MuJoCo holds its time
                # constant at >= 2 steps): held against it at F, the stroke sank into the soft
                # stop, and when the fine steps resumed, the stiff stop flung the body off it
                # (0.1 m, J^ = 0.05, m^ = 20: 0.1 mm off at touchdown, the landing load 31 or
                # 43 N where it is 32.6 N with fine flight steps). Released instead, the body
                # drifted off the stop. So in coarse flight the stroke is locked at full
                # extension, unloaded; the CoM moves the same (internal forces), and
                # descend() hands the stroke back to the stop and the actuator's hold.
                sim.push(False)
                sim.lock_stroke(sim.l_acc)
                coarse = self.coarse_flight = True
            dt = opt.timestep
            z_prev, v_prev = z, v
            self.step()
            self.flight_steps += coarse
            z, v = sim.com()
            if sim.ground_force() > 0.0:
                raise Diverged("the foot touched the ground again before the apex")
            if v <= 0.0:
                frac = v_prev / (v_prev - v)  # velocity is linear in time in free flight
                t_apex = sim.data.time - dt + frac * dt
                z_apex = z_prev + 0.5 * v_prev * frac * dt  # area under the velocity line
                out.t_apex = t_apex * sim.scale.time
                out.h_max = (z_apex - self.z_liftoff) * sim.scale.length
                return

    def descend(self) -> None:
        """Coarse RK4 steps down from the apex while touchdown is far; then fine Euler again
        (on the ground the stiff contact is what the fine steps resolve)."""
        sim = self.sim
        margin = FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop + sim.flight_dt
        coarse = self.coarse_flight
        while coarse and sim.time_to_touchdown() > margin:
            self.step()
            self.flight_steps += 1
            if sim.ground_force() > 0.0:
                raise Diverged("the foot reached the ground within one flight step")
        sim.use_flight_steps(False)
        if coarse:  # the stop and the actuator's hold again (see flight())
            sim.unlock_stroke()
            sim.push(True)

    def step_to_stop(self, accel: float) -> None:
        """One fine step, shortened if the stroke would pass its end stop within it: the stop
        then strikes from a step boundary, and the CoM, which the ground still accelerates
        until the stop catches the leg, is not carried past the catch by up to a step (its
        velocity at lift-off moved by up to 0.017 % with where the step grid fell)."""
        sim = self.sim
        gap = sim.l_acc + TOUCHDOWN_DEPTH - float(sim.qpos[sim.stroke_q])
        v = float(sim.qvel[sim.stroke_v])
        # semi-implicit Euler at the stroke's relative acceleration: after a step h the stroke
        # has moved h (v + h accel)
        self.step_within((math.sqrt(v * v + 4.0 * accel * gap) - v) / (2.0 * accel)
                         if gap > 0.0 and accel > 0.0 else 0.0)

    def step_within(self, h: float) -> None:
        """One fine step, or one of h [scaled] where 0 < h < dt: an event that would fall
        inside the step then falls on its end."""
        sim = self.sim
        if 0.0 < h < sim.dt:
            sim.model.opt.timestep = h
            self.step()
            sim.model.opt.timestep = sim.dt
        else:
            self.step()

    def step_to_ground(self) -> None:
        """One fine step, shortened if the foot would pass the ground within it: contact then
        starts at a step boundary, so the impact does not depend on where in a step it falls."""
        sim = self.sim
        z, v = float(sim.data.qpos[sim.leg_q]), float(sim.data.qvel[sim.leg_v])
        # semi-implicit Euler, g = 1: after a step h the foot is at z + h (v - h). Aim just
        # below the ground, so the next step surely starts with the contact in place.
        z += TOUCHDOWN_DEPTH
        self.step_within(0.5 * (v + math.sqrt(v * v + 4.0 * z)) if z > 0.0 else 0.0)

    def land(self) -> None:
        """From the apex down to touchdown, then braking (or locked) until at rest."""
        sim, out = self.sim, self.out
        scale = sim.scale
        qvel = sim.data.qvel
        self.descend()
        if sim.config.landing == Landing.LOCKED:
            # Locked while still in the air, so that the whole robot strikes as one. descend()
            # has just handed the stroke back to the stiff end stop and the actuator's hold;
            # for half the fine stretch left before touchdown the stop settles under that
            # hold, then the lock takes over from it. (Before coarse flight locked the stroke,
            # this wait let the stop take back the penetration the coarse steps had allowed;
            # now, locked at once, the load moves by 3e-5 at l = 1 m.)
            ring_out_end = sim.data.time + 0.5 * FLIGHT_FINE_STOP_TIMES * sim.time_scales.stop
            while sim.data.time < ring_out_end and sim.time_to_touchdown() > sim.dt:
                self.step()
            sim.lock_stroke()
            sim.push(False)
        while True:
            t_strike, v_strike = sim.data.time, abs(float(qvel[sim.leg_v]))
            self.step_to_ground()
            if sim.ground_force() > 0.0:
                break
        # That step began with the foot on the ground (step_to_ground): its forces, computed
        # from its starting state, are the impact's first, and with a damped contact, whose
        # damper takes the full striking speed at once, its largest.
        out.t_touchdown = t_strike * scale.time
        peak = sim.leg_force()
        v_land = max(v_strike, 1e-12)
        self.enter(Phase.LANDING)
        braked = sim.config.landing == Landing.BRAKE
        if braked:
            # The actuator held the stroke extended at F in the air, and still presses F as the
            # leg strikes; through the impact the brake keeps F, then holds the body's weight
            # and damps what is left of the stroke's motion.
            gain = BRAKE_GAIN * sim.force / v_land
            sim.brake_stroke(gain, hold=sim.force)
        limit = SETTLED_SPEED_FRACTION * self.v_liftoff
        quiet_needed = SETTLED_CONTACT_TIMES * sim.time_scales.contact
        impact_end = self.watch_end()
        quiet_since = None
        # After the impact the load and the quiet are checked every CHUNK_STEPS steps, on a
        # grid counted from the impact's end, not wherever a chunk happens to end: a state
        # sample ends a chunk too, and t_settled moved with the sample rate (by 0.2 ms, 200
        # steps, at l = 1 cm, between 1 kHz and no samples).
        next_check = None  # [steps]
        while True:
            if sim.data.time < impact_end:
                self.step()
            else:
                if next_check is None:
                    if braked:
                        sim.brake_stroke(gain, hold=sim.m_body)
                        peak = max(peak, self.mid_braking())
                    next_check = self.steps + CHUNK_STEPS
                self.advance(next_check - self.steps)
                if self.steps < next_check:  # the chunk ended at a sample
                    continue
                next_check += CHUNK_STEPS
            peak = max(peak, sim.leg_force())
            if abs(qvel[sim.leg_v]) < limit and abs(qvel[sim.stroke_v]) < limit:
                quiet_since = sim.data.time if quiet_since is None else quiet_since
                if sim.data.time - quiet_since >= quiet_needed:
                    break
            else:
                quiet_since = None
        out.peak_leg_load_landing = peak * scale.force
        out.t_settled = self.seconds()
        self.enter(Phase.SETTLED)
        out.message = "jumped, landed and settled"

