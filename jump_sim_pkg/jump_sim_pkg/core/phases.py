"""The phases of a jump under the sim's own control (Jump: crouch, stroke and catch, flight
to the apex; landing.py's LandingRun takes it on from there), told to a Stepper (stepper.py)
that advances the simulation, seen through its named readouts (simulation.py). No ROS."""

from __future__ import annotations

import math

from jump_sim_pkg.core.outcome import JumpOutcome, Landing, Phase, Status
from jump_sim_pkg.core.simulation import Diverged, JumpSimulation
from jump_sim_pkg.core.landing import LandingRun
from jump_sim_pkg.core.statics import stand
from jump_sim_pkg.core.stepper import (FINE_APPROACH_CONTACT_TIMES, LIFTOFF_FINE_STOP_TIMES,
                                       TOUCHDOWN_DEPTH, Cancelled, RunLimit, Stepper,
                                       steps_above_ground, watch_end)

# The crouch: the robot placed at rest on its contacts (statics.stand) stands still this
# many ground-contact time constants before the push: its first state samples show it at rest,
# and a rest that was not one would show as motion before the stroke.
CROUCH_CONTACT_TIMES = 2.0  # [-]
# A motor's power F v peaks inside the stroke (at half its no-load speed), between steps the
# jump need not read: during a motor's push the state is read at least this many times per
# stroke time (TimeScales.stroke), so that the largest reading is within ~1e-4 of the peak.
STROKE_READS = 200  # [-]


class StrokeMeter:
    """The actuator's largest force and power along the stroke, read after every C call of
    the push (Stepper.watch) [scaled]."""

    def __init__(self, sim: JumpSimulation) -> None:
        self.sim = sim
        self.force = 0.0
        self.power = 0.0

    def read(self) -> None:
        force = self.sim.actuator_force()
        self.force = max(self.force, force)
        self.power = max(self.power, force * self.sim.stroke_speed())


class LoadMeter:
    """The largest compressive load in the leg column [scaled], read after the steps a phase
    watches (Stepper.watched_steps reads it after every one)."""

    def __init__(self, sim: JumpSimulation, peak: float = 0.0) -> None:
        self.sim = sim
        self.peak = peak

    def read(self) -> None:
        load = self.sim.leg_force()
        if load > self.peak:
            self.peak = load


class Jump:
    """The phases of one run (scaled units inside, SI in the outcome): what the robot does,
    told to the Stepper that advances it, seen through the simulation's named readouts."""

    # Free flight in coarse RK4 steps, the stroke locked (flight()); a run whose stroke an
    # outside controller drives (controlled.py) keeps the fine steps and the stroke free.
    COARSE_FLIGHT = True

    def __init__(self, sim: JumpSimulation, outcome: JumpOutcome, t_end: float, on_sample,
                 on_phase, should_stop) -> None:
        """t_end: the run's limit of sim time [scaled]."""
        self.sim = sim
        self.out = outcome
        self.stepper = Stepper(sim, outcome, t_end, on_sample, on_phase, should_stop)
        self.crouch_time = CROUCH_CONTACT_TIMES * sim.time_scales.contact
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
            self.land()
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

    def land(self) -> None:
        """From the apex on: landing.py's phases."""
        LandingRun(self).land()

    def crouch(self) -> None:
        """At rest on the ground, the actuator off, for crouch_time."""
        sim = self.sim
        sim.push(False)
        stand(sim)
        self.stepper.enter(Phase.CROUCHED)
        while sim.time() < self.crouch_time:
            self.stepper.advance(math.ceil((self.crouch_time - sim.time()) / sim.dt))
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
        meter = StrokeMeter(sim)
        self.stepper.watch = meter.read
        if sim.robot.has_motor:
            self.stepper.watch_dt = sim.time_scales.stroke / STROKE_READS
        peak = self.to_catch()
        self.stepper.watch, self.stepper.watch_dt = None, math.inf
        out.stroke_time = out.t_catch - out.t_stroke_start
        out.peak_actuator_force = meter.force * scale.force
        out.peak_actuator_power = meter.power * scale.force * scale.velocity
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
        sim, stepper = self.sim, self.stepper
        peak = 0.0
        # The ground takes the actuator's force as a step, and its first step carries the
        # stroke's largest load (11 % over the steady one at 2 m, m^ = 20, J^ = 0.05): watched
        # step by step, as the landing's impact is. Read only at the ends of chunks, which
        # samples cut too, the reported peak moved with the sample rate.
        transient_end = watch_end(self.sim)
        # relative, with the leg standing [scaled]; a motor's at standstill, its most
        stroke_accel = sim.stroke_accel_bound()
        if sim.mid_stroke_dt > 0.0:
            peak = self.mid_stroke(transient_end)
            transient_end = watch_end(self.sim)  # the contact takes the load back, step by step
        meter = LoadMeter(sim, peak)
        while True:
            # While the stop is surely out of reach: chunks in C, or in the transient every
            # step read in one loop; the last steps before the catch one by one.
            short = self.steps_short_of_stop()
            if sim.time() < transient_end:
                most = min(short, math.ceil((transient_end - sim.time()) / sim.dt))
                if most >= 2:
                    stepper.watched_steps(most, meter.read)
                    continue
            elif stepper.chunk_size(short) >= 2:
                stepper.step(stepper.chunk_size(short))
                meter.read()
                continue
            q_prev, v_prev, t_prev = sim.stroke(), sim.body_speed(), sim.time()
            self.step_to_stop(stroke_accel)
            meter.read()
            if sim.stroke() >= sim.l_acc:
                self.catch_between(q_prev, v_prev, t_prev)
                return meter.peak

    def catch_between(self, q_prev: float, v_prev: float, t_prev: float) -> None:
        """The stroke reached l_acc within the last step, which began at stroke q_prev, body
        speed v_prev, time t_prev [scaled]: out's stroke-end speed and catch time, linearly
        interpolated to where it reached l_acc."""
        sim, out = self.sim, self.out
        q, v_body = sim.stroke(), sim.body_speed()
        frac = (sim.l_acc - q_prev) / (q - q_prev) if q > q_prev else 1.0
        out.v_stroke_end = (v_prev + frac * (v_body - v_prev)) * sim.scale.velocity
        out.t_catch = (t_prev + frac * (sim.time() - t_prev)) * sim.scale.time

    def steps_short_of_stop(self) -> int:
        """Fine steps that surely end before the stroke reaches its end stop: those to half
        the distance left, at the largest acceleration the push can give the stroke (its
        bound over the reduced mass, the leg free to rise, + g)."""
        sim = self.sim
        gap, v = 0.5 * (sim.l_acc - sim.stroke()), abs(sim.stroke_speed())
        accel = max(sim.push_bound(), 0.0) / sim.scaled.reduced_mass + 1.0
        reach = (math.sqrt(v * v + 2.0 * accel * gap) - v) / accel if gap > 0.0 else 0.0
        return int(reach / sim.dt)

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
        approach = FINE_APPROACH_CONTACT_TIMES * sim.time_scales.contact

        def time_left() -> float:
            """[scaled] until the catch at the held stroke's most acceleration from now (the
            push's bound: it never rises), less the approach"""
            gap, v = sim.l_acc - sim.stroke(), sim.stroke_speed()
            accel = sim.stroke_accel_bound()
            if not accel > 0.0:  # a motor at its terminal speed: no faster than now
                return gap / v - approach if v > 0.0 else math.inf
            return (math.sqrt(v * v + 2.0 * accel * max(gap, 0.0)) - v) / accel - approach

        meter = LoadMeter(sim)
        # A stroke shorter than its transient and the approach: to_catch() takes it there.
        # Every step read, in stretches of at most half the time left (it shrinks by about a
        # step a step: the stroke accelerates at most at the bound).
        while sim.time() < transient_end:
            left = time_left()
            if left <= 0.0:
                return meter.peak
            self.stepper.watched_steps(min(math.ceil((transient_end - sim.time()) / sim.dt),
                                           max(int(0.5 * left / sim.dt), 1)), meter.read)
        peak = meter.peak
        # At a constant force the first stretch reaches the approach; a motor's force falls
        # with speed, so the stroke takes longer than time_left() says and the stretches go on
        # while it says more than one step is left.
        while (count := int(time_left() / sim.mid_stroke_dt)) >= 2:
            peak = max(peak, self.stepper.held_steps(count))
        return peak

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
        coarse_from = sim.time() + LIFTOFF_FINE_STOP_TIMES * sim.time_scales.stop
        coarse = False
        z, v = sim.com()
        while True:
            if self.COARSE_FLIGHT and not coarse and sim.time() >= coarse_from:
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
            # Half the time left to the apex in one C call (the CoM slows at g, 1 in scaled
            # units: v of it is left), so that the last steps are taken one by one.
            most = int(0.5 * v / dt)
            if coarse:  # the stroke locked: the foot rises with the CoM until the apex
                self.stepper.flight_step(max(most, 1))
            else:  # so are those that might bring the foot down, and the last before the
                # coarse steps, which the step-by-step check of the time has always ended
                most = min(most, steps_above_ground(sim))
                if self.COARSE_FLIGHT:
                    most = min(most, math.ceil((coarse_from - sim.time()) / dt) - 1)
                self.stepper.advance(max(most, 1))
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
