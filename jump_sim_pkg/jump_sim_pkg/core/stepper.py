"""How MuJoCo advances a jump: steps in chunks run in C with nothing decided between them,
the state samples and phase events on their schedule, real-time pacing, the periodic checks
(divergence, cancel, the run's limits), a step shortened so that an event falls on its end,
and the stretches stepped with the leg held, and how long the fine steps go on around each
event. What happens in the jump (its phases) is jump.py's and landing.py's; they ask this
stepper to advance and the simulation (simulation.py) what it sees. No ROS."""

from __future__ import annotations

import math
import time
from typing import Callable, Optional

import mujoco

from jump_sim_pkg.core.outcome import Control, JumpOutcome, Phase, Sample
from jump_sim_pkg.core.simulation import JumpSimulation

# Steps taken in C between state samples while no event is near, at most [-]; also how often
# the periodic checks run (divergence, cancel, real-time pacing, run limits): every CHUNK_STEPS
# steps, or every CHUNK_STEPS fine steps' worth of sim time, whichever comes first (a coarse
# flight step is a hundredth of sqrt(l/g): 256 of them would leave a whole flight unpaced, so
# a C call of them ends where that time falls, flight_step).
CHUNK_STEPS = 256  # [-]
# Most steps one run may take: a robot whose time scales need more is refused rather than
# left to run for hours.
MAX_STEPS = 5_000_000  # [-]
# A paced run sleeps at most this long at a time before it asks whether to stop [s].
PACE_SLICE = 0.05  # [s]
# A run whose phase lasts longer than this in wall time sends its phase event again [s].
HEARTBEAT_PERIOD = 1.0  # [s]

# The foot is brought this far below the ground by the step that ends at touchdown [l].
TOUCHDOWN_DEPTH = 1e-12  # [l]
# After touchdown (and after the actuator comes on) every step is watched for the peak
# load for this long, in time constants of the ground contact (or of the end stop, if
# longer); after that, at the end of each chunk of steps.
IMPACT_CONTACT_TIMES = 20.0  # [-]
# The middle of the stroke is stepped coarsely with the leg held (simulation.MID_STROKE_STEPS).
# The fine steps resume, and the leg goes back to the contact alone, FINE_APPROACH_CONTACT_TIMES
# ground-contact time constants before the catch, so that the contact settles again before the
# stop strikes. The stroke's first steps (its largest load) and the catch are fine steps
# throughout.
FINE_APPROACH_CONTACT_TIMES = 40.0  # [-]
# Free flight is stepped with RK4 at a coarse timestep (simulation.FLIGHT_STEPS_PER_FALL_TIME).
# Before touchdown, fine steps for this long, in end-stop time constants: the stiff stop settles
# again before the foot lands.
FLIGHT_FINE_STOP_TIMES = 40.0  # [-]
# After lift-off, fine steps while the catch rings out for this long [end-stop time constants],
# to some 5e-4 of its swing (the stop is critically damped); the coarse flight's lock takes
# what is left of it, an internal motion that does not move the centre of mass: h_max is the
# same to 1e-11 whether the coarse steps start at once or after 40 (bench_sweep's 80 designs),
# the braked landing's loads to 1e-5.
LIFTOFF_FINE_STOP_TIMES = 10.0  # [-]


class Cancelled(Exception):
    """Raised inside a run when its should_stop callback answers True."""


class RunLimit(Exception):
    """Raised inside a run that reached its sim-time limit or MAX_STEPS."""


class Pacer:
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

    def restart(self, sim_time: float) -> None:
        """Hold the run to the wall clock from now on, as if at sim_time [scaled] now."""
        if self.factor > 0.0:
            self.start = time.perf_counter() - sim_time * self.time_unit / self.factor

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


class Stepper:
    """Advances one run's simulation (scaled units) and says what happened on the way: the
    state samples (on_sample), the phase events (on_phase), the steps taken by phase."""

    def __init__(self, sim: JumpSimulation, outcome: JumpOutcome, t_end: float,
                 on_sample: Optional[Callable[[Sample], None]] = None,
                 on_phase: Optional[Callable[[Sample], None]] = None,
                 should_stop: Optional[Callable[[], bool]] = None) -> None:
        self.sim = sim
        # MuJoCo's model, data and options, held for the step loop
        self._model, self._data, self._opt = sim.model, sim.data, sim.model.opt
        self.out = outcome
        self.t_end = t_end  # [scaled sim time] the run's limit
        self.on_sample = on_sample
        self.on_phase = on_phase
        self.should_stop = should_stop
        self.phase = Phase.CROUCHED
        self.steps = 0
        self.flight_steps = 0
        self.phase_started_at = 0  # [steps] when the current phase began
        self.next_housekeeping = 0  # [steps]
        self.next_housekeeping_time = 0.0  # [scaled sim time]
        period = sim.config.sample_period
        self.sample_dt = period / sim.scale.time if period > 0 else math.inf
        self.next_sample = 0.0
        # Paced runs wait for the wall clock at each sample and phase event, not only at the
        # periodic checks: those come every ~20 ms of sim time, and the samples in between
        # would go out in a burst that a reader of depth 5 mostly drops.
        self.pacer = Pacer(sim.config.real_time_factor, sim.scale.time, should_stop,
                           self.heartbeat)
        self.last_event = time.perf_counter()  # [s] wall time of the last phase event
        self.paced = sim.config.real_time_factor > 0.0
        self.next_poll = time.perf_counter()
        # Called after every C call while set, which then spans at most watch_dt of sim time
        # (the stroke's meter, phases.StrokeMeter).
        self.watch: Optional[Callable[[], None]] = None
        self.watch_dt = math.inf  # [scaled sim time]
        # An outside controller's period (controlled.py): called at its every start, which a
        # C call of steps then never passes; the tick falls on the step boundary nearest it.
        self.control: Optional[Callable[[], None]] = None
        self.control_dt = math.inf  # [scaled sim time]
        self.next_control = math.inf  # [scaled sim time]
        self._control_start = 0.0  # [scaled sim time]
        self._ticks = 0

    def step(self, steps: int = 1) -> None:
        """`steps` steps in one C call (which releases the GIL); then the state sample if one
        fell due, and the periodic checks if they did."""
        mujoco.mj_step(self._model, self._data, nstep=steps)
        self.steps += steps
        if self.watch is not None:
            self.watch()
        now = self._data.time
        if now >= self.next_sample:
            # the next period on, or now: a step longer than the period (mid-stroke) does not
            # leave the schedule behind, to catch up later in a burst
            self.next_sample = max(self.next_sample + self.sample_dt, now)
            if self.on_sample is not None:
                if self.paced:  # no sample before its wall-clock time
                    self.pacer.wait(now)
                self.on_sample(self.sim.sample(self.phase))
        if now >= self.next_control - 0.5 * self._opt.timestep:
            self._tick()
        if self.steps >= self.next_housekeeping or now >= self.next_housekeeping_time:
            self.housekeeping()

    def watched_steps(self, most: int, read: Callable[[], None]) -> None:
        """Up to `most` single steps (chunk_size's count), `read` after each (and the watch),
        in one loop with nothing else in it: the state sample, control tick and periodic
        checks that fall due come after its last step, as after a chunk in C."""
        count = self.chunk_size(most)
        model, data, watch = self._model, self._data, self.watch
        for _ in range(count - 1):
            mujoco.mj_step(model, data)
            if watch is not None:
                watch()
            read()
        self.steps += count - 1
        self.step()
        read()

    def flight_step(self, most: int = 1) -> None:
        """Up to `most` steps in one C call (chunk_size), counted as coarse flight steps too;
        the call ends by the time of the next periodic checks."""
        due = math.ceil((self.next_housekeeping_time - self._data.time) / self._opt.timestep)
        steps = self.chunk_size(min(most, max(due, 1)))
        self.step(steps)
        self.flight_steps += steps

    def chunk_size(self, most: int) -> int:
        """How many steps may go in one C call: at most `most` and CHUNK_STEPS, ending with the
        step that reaches the next state sample, at least one."""
        chunk = min(most, CHUNK_STEPS)
        if self.watch_dt < math.inf:
            chunk = min(chunk, int(self.watch_dt / self._opt.timestep))
        if self.next_sample < math.inf:
            chunk = min(chunk, math.ceil((self.next_sample - self._data.time)
                                         / self._opt.timestep))
        if self.next_control < math.inf:  # the step nearest the tick ends the chunk
            chunk = min(chunk, math.ceil((self.next_control - self._data.time)
                                         / self._opt.timestep - 0.5))
        return max(chunk, 1)

    def start_control(self, tick: Callable[[], None], period: float) -> None:
        """Call `tick` now and at the start of every `period` [scaled] of sim time from now."""
        self.control, self.control_dt = tick, period
        self._control_start, self._ticks = self._data.time, 0
        self._tick()

    def _tick(self) -> None:
        """A control period starts (paced: at its wall time); the next is due one period on
        from the previous due time, counted from the start so that no rounding piles up."""
        if self.paced:
            self.pacer.wait(self._data.time)
        self.control()
        if self._ticks == 0:  # the first may wait for a controller to come: paced from here
            self.pacer.restart(self._data.time)
        self._ticks += 1
        self.next_control = self._control_start + self._ticks * self.control_dt

    def advance(self, most: int) -> None:
        """Up to `most` steps with nothing to watch, in one C call where it can."""
        self.step(self.chunk_size(most))

    def step_within(self, h: float) -> None:
        """One fine step, or one of h [scaled] where 0 < h < dt: an event that would fall
        inside the step then falls on its end."""
        sim = self.sim
        if 0.0 < h < sim.dt:
            self._opt.timestep = h
            self.step()
            self._opt.timestep = sim.dt
        else:
            self.step()

    def held_steps(self, count: int, dt: Optional[float] = None) -> float:
        """`count` RK4 steps of dt [scaled] (or of mid_stroke_dt) with the leg held (none if
        fewer than 2), in chunks that samples may cut: the count is fixed before, so what the
        run measures does not depend on the sample rate. The peak leg load [scaled] on the
        way."""
        sim = self.sim
        peak = 0.0
        if count < 2:
            return peak
        sim.hold_leg(dt)
        end = self.steps + count
        while self.steps < end:
            self.step(self.chunk_size(end - self.steps))
            peak = max(peak, sim.leg_force())
        sim.release_leg()
        return peak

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
        self.pacer.wait(self._data.time)
        if self.should_stop is not None and time.perf_counter() >= self.next_poll:
            self.next_poll = time.perf_counter() + 1e-3
            if self.should_stop():
                raise Cancelled()
        if self._data.time > self.t_end or self.steps > MAX_STEPS:
            raise RunLimit()

    def emit(self, callback) -> None:
        if callback is not None:
            callback(self.sim.sample(self.phase))

    def enter(self, phase: Phase) -> None:
        """The run is in `phase` from now: its event goes out (paced: at its wall time)."""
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
        """The sim time [s]."""
        return self._data.time * self.sim.scale.time


def watch_end(sim: JumpSimulation) -> float:
    """[scaled] sim time until which every step is watched for a load's peak, from now:
    IMPACT_CONTACT_TIMES of the slower of ground contact and end stop."""
    ts = sim.time_scales
    return sim.time() + IMPACT_CONTACT_TIMES * max(ts.contact, ts.stop)


def steps_above_ground(sim: JumpSimulation) -> int:
    """Fine steps that surely end with the foot in the air: half the soonest it could reach
    the ground, falling at g and pulled down by the actuator's whole force on the leg alone
    (the sim's own hold pulls it less). None under outside control: a controller may drive
    the stroke into its lower stop in the air, whose force on the leg has no such bound."""
    if sim.config.control == Control.EXTERNAL:
        return 0
    z, v = sim.leg_height(), -sim.leg_speed()  # v > 0 falling
    if z <= 0.0:
        return 0
    accel = 1.0 + sim.force / sim.m_leg  # [scaled], g = 1
    soonest = (math.sqrt(v * v + 2.0 * accel * z) - v) / accel
    return int(0.5 * soonest / sim.dt)
