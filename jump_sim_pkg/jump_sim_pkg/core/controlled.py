"""The phases of a jump whose stroke an outside controller drives (SimConfig.control EXTERNAL).

The sim stands the robot at rest on its contact (the crouch every run starts with), then
hands the stroke over: from then on, at the start of every control period, the state goes out
(on_control) and the controller's stroke force comes in (control.CommandSlot), clipped to what
the actuator gives, held for the period. The phases no longer act; they observe and measure as
the sim's own do (phases.py, landing.py): the catch where the stroke first reaches its end
stop, lift-off, the apex and h_max, touchdown, the loads, rest. Every step is fine (Euler on
the ground, RK4 in the air): the coarse flight steps lock the stroke, which is the
controller's, and the held-leg stretches fix the push's force in advance. No ROS."""

from __future__ import annotations

import math
from typing import Callable, Optional

from jump_sim_pkg.core.control import CommandSlot, ControllerRefused, ControllerSilent, Stopped
from jump_sim_pkg.core.landing import LandingRun
from jump_sim_pkg.core.outcome import JumpOutcome, Phase, Sample, Status
from jump_sim_pkg.core.phases import STROKE_READS, Jump, StrokeMeter
from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.stepper import Cancelled, watch_end


class ControlledJump(Jump):
    """The phases of one run under outside control (scaled units inside, SI in the outcome
    and in what the controller sees and sends)."""

    COARSE_FLIGHT = False

    def __init__(self, sim: JumpSimulation, outcome: JumpOutcome, t_end: float, on_sample,
                 on_phase, should_stop, commands: CommandSlot,
                 on_control: Optional[Callable[[Sample], None]]) -> None:
        super().__init__(sim, outcome, t_end, on_sample, on_phase, should_stop)
        self.commands = commands
        self.on_control = on_control
        self.should_stop = should_stop
        self.period = 1.0 / (sim.config.control_rate * sim.scale.time)  # [scaled]
        if self.period < sim.dt:  # a tick a step would be a command a step, not a period
            raise ValueError(
                f"control_rate: {sim.config.control_rate:g} Hz is faster than this robot's "
                f"steps ({1.0 / (sim.dt * sim.scale.time):.6g} a second of sim time); at most "
                f"that")
        self.force: Optional[float] = None  # [N] the command applied now
        self.transient_end = 0.0  # [scaled] until then every step is watched for the peak

    def run(self) -> None:
        """Jump.run, with a silent controller's end made an outcome, and the messages saying
        who drove the stroke."""
        out = self.out
        try:
            super().run()
        except ControllerSilent as silence:
            out.status = Status.TIMEOUT
            out.message = (f"outside control ended the run during "
                           f"{self.stepper.phase.name.lower()} at {self.stepper.seconds():.6g} s"
                           f" of sim time: {silence}")
            return
        except ControllerRefused as refusal:
            out.status, out.message = Status.REJECTED, str(refusal)
            return
        except Stopped:
            raise Cancelled() from None
        if out.status == Status.OK:
            out.message = "outside control: " + out.message

    def tick(self) -> None:
        """A control period starts: the state goes out, the command that answers it (in
        lockstep) or the newest one comes in and drives the stroke for the period."""
        sim, config, out = self.sim, self.sim.config, self.out
        sample = sim.sample(self.stepper.phase)
        seen = self.commands.count()
        if self.on_control is not None:
            self.on_control(sample)
        if config.lockstep:
            try:
                force = self.commands.after(seen, config.command_timeout, self.should_stop)
            except ControllerSilent:
                raise ControllerSilent(
                    f"no command answered the state at {sample.time:.6g} s within "
                    f"{config.command_timeout:g} s of wall time (lockstep)") from None
        else:
            force, age = self.commands.newest()
            if age > config.command_timeout:
                raise ControllerSilent(f"no command for {age:.3g} s of wall time, more than "
                                       f"command_timeout {config.command_timeout:g} s")
            force = 0.0 if force is None else force
        out.commands += 1
        out.commands_clipped += sim.command_stroke(force / sim.scale.force)
        if force != self.force:  # a step in the push: its transient is watched step by step
            self.force = force
            self.transient_end = watch_end(sim)

    def stroke(self) -> bool:
        """Control from now on; the stroke watched step by step until the foot leaves the
        ground: the catch (where the stroke first reaches l_acc, interpolated as in
        Jump.to_catch), then lift-off (as in Jump.to_liftoff)."""
        sim, out, stepper = self.sim, self.out, self.stepper
        sim.take_commands()
        if sim.robot.has_foot:  # the body leaves its lower stop (GroundContact.crouched_solref)
            sim.set_contact(stroke_held=False)
        out.t_stroke_start = stepper.seconds()
        stepper.enter(Phase.STROKE)
        meter = StrokeMeter(sim)
        stepper.watch = meter.read
        if sim.robot.has_motor:  # its power's peak, as Jump.stroke reads it
            stepper.watch_dt = sim.time_scales.stroke / STROKE_READS
        self.commands.forget()  # a run's commands are those of its own periods
        stepper.start_control(self.tick, self.period)
        peak, caught = 0.0, False
        while True:
            # Chunks in C while the push stays as it is (no transient to watch), presses the
            # leg down (a pull could lift it) and cannot reach the stop within the chunk.
            if not caught and sim.time() >= self.transient_end and (self.force or 0.0) >= 0.0:
                chunk = self.steps_short_of_stop()
                if chunk >= 2:
                    stepper.advance(chunk)
                    peak = max(peak, sim.leg_force())
                    continue
            q_prev, v_prev, t_prev = sim.stroke(), sim.body_speed(), sim.time()
            z_com, v_com = sim.com()
            stepper.step()
            peak = max(peak, sim.leg_force())
            if not caught and sim.stroke() >= sim.l_acc:
                caught = True
                self.catch_between(q_prev, v_prev, t_prev)
                out.stroke_time = out.t_catch - out.t_stroke_start
                self._metered(meter)
                if sim.robot.has_foot:  # the stop holds the stroke: the contact moves it all
                    sim.set_contact(stroke_held=True)
            if sim.ground_force() <= 0.0 and sim.leg_speed() > 0.0:
                break
        if not caught:  # it left the ground before the stroke's end: the push ends here
            self._metered(meter)
        out.t_liftoff = t_prev * sim.scale.time
        out.v_liftoff = v_com * sim.scale.velocity
        out.e_los = out.v_liftoff / out.v_stroke_end if out.v_stroke_end > 0.0 else 0.0
        self.z_liftoff, self.v_liftoff = z_com, v_com
        out.peak_leg_load_stroke = peak * sim.scale.force
        stepper.enter(Phase.FLIGHT)
        return True

    def _metered(self, meter: StrokeMeter) -> None:
        """The push is over: its largest force and power into the outcome."""
        sim, out = self.sim, self.out
        self.stepper.watch, self.stepper.watch_dt = None, math.inf
        out.peak_actuator_force = meter.force * sim.scale.force
        out.peak_actuator_power = meter.power * sim.scale.force * sim.scale.velocity

    def land(self) -> None:
        """From the apex on, landing.py's watch without its brake: the controller lands it."""
        LandingRun(self).land(sim_brakes=False)
