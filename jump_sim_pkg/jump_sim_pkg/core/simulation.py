"""A robot's MuJoCo model and data, with named readouts and the controls a jump needs (push,
brake, lock, hold, the contact's tuning and the integrator), and the timestep policy. The
model is in scaled units (length l, mass M, time sqrt(l/g): robot.Scale), and so are the
readouts; a state sample (sample()) is in SI. The stepper (stepper.py) advances it and the
jump's phases (jump.py) drive it. No ROS."""

from __future__ import annotations

import math
from typing import Optional

import mujoco

from jump_sim_pkg.core.outcome import Phase, Sample, SimConfig
from jump_sim_pkg.core.robot import (GroundContact, RobotSpec, Scale, ScaledRobot, TimeScales,
                                build_model)

# Timestep policy: steps per end-stop time constant (MuJoCo needs >= 2), per stroke, per
# sqrt(l/g). The stop is the fastest thing in the robot; the stroke sets the accuracy of v_acc.
STEPS_PER_STOP_TIME = 4.0  # [-]
STEPS_PER_STROKE = 4000.0  # [-]
STEPS_PER_FALL_TIME = 2000.0  # [-]
# Smallest timestep the policy may choose [sqrt(l/g)]: a robot whose time scales need a
# smaller one is refused rather than left to run for hours.
MIN_TIMESTEP = 1e-8  # [sqrt(l/g)]
# The middle of the stroke is smooth: the body accelerates under a constant force while the
# leg stands on the ground under a constant load (F and its own weight), so it is stepped with
# RK4, which follows constant acceleration exactly, at MID_STROKE_STEPS steps per stroke (and
# at most MID_STROKE_CONTACT_TIMES ground-contact time constants a step), with the leg held
# where it stands (the coarse steps cannot resolve its stiff contact, and MuJoCo would soften
# it to 2 steps' time constant).
MID_STROKE_STEPS = 200.0  # [-]
MID_STROKE_CONTACT_TIMES = 25.0  # [-]
# Free flight is stepped with RK4 at a coarse timestep: only gravity acts on the centre of
# mass there, so its path is a parabola that RK4 follows exactly at any step (Euler's would
# be off by g dt / v in h_max); the stop's internal motion is all the coarse step blurs (MuJoCo
# raises its time constant to 2 dt), and the fine steps before touchdown undo that: h_max and
# both landing loads agree to 6 digits for flight steps from 1 to 6.4 ms at l = 1 m (this
# policy: 3.2 ms there). Steps per sqrt(l/g), at most one per state sample:
FLIGHT_STEPS_PER_FALL_TIME = 100.0  # [-]

# MuJoCo warning names by their index in mjData.warning
WARNING_NAMES = {int(kind): name for name, kind in mujoco.mjtWarning.__members__.items()
                  if name != "mjNWARNING"}


def _column_load(ground: float, stroke_force: float, stop_force: float) -> float:
    """Compressive force in the leg column: the larger of its two ends [any force unit].

    Foot end: the ground's normal force. Top end: what the body presses on it along the
    stroke, the actuators' force plus the end-stop and lock forces (negative = tension).
    """
    return max(ground, stroke_force + stop_force, 0.0)


def _foot_time(r: ScaledRobot, contact: GroundContact) -> float:
    """The shortest time constant of a foot's contact [scaled], as the stop's sets the steps:
    of the spring on the leg alone and on the held robot, and of MuJoCo's solref for each
    (which a high damping ratio or a light leg under a heavy body shortens, and which MuJoCo
    would raise to 2 steps, softening the pad: at m^ = 20 with zeta_foot = 3, on the stop's
    steps alone, the locked landing comes out 37 % low). inf without a foot: the column's hard
    contact is the stop's stiffness."""
    if not contact.is_pad:
        return math.inf
    times = []
    for mass, held in ((r.leg_mass, False), (r.leg_mass + r.body_mass, True)):
        times += [math.sqrt(mass / r.contact_stiffness),
                  contact.solref(r.leg_mass, r.body_mass, held)[0]]
    return min(times)


class Diverged(Exception):
    """The run has left what MuJoCo can follow: a warning, or a state that is not finite."""


class JumpSimulation:
    """A robot's MuJoCo model and data with named readouts, in SI units.

    Named access is resolved once here (joint and actuator addresses); the step loop then reads
    plain array slots, since a named lookup per step would cost more than the step itself.
    """

    def __init__(self, robot: RobotSpec, config: SimConfig = SimConfig()) -> None:
        robot.check()
        config.check()
        self.robot = robot
        self.config = config
        self.scale = Scale.of(robot)
        self.scaled = ScaledRobot.of(robot, config.force_scale)
        self.time_scales = TimeScales.of(self.scaled)
        self.contact = GroundContact.of(self.scaled, robot, config.damping_ratio)
        self.dt = _fine_timestep(self)
        self.flight_dt = _flight_timestep(self)
        # RK4 steps of the middle of the stroke, leg held (phases.Jump.mid_stroke); 0: unused
        self.mid_stroke_dt = _mid_stroke_timestep(self)
        try:
            self.model = build_model(robot, config.force_scale, self.dt, config.damping_ratio,
                                     scaled=self.scaled)
        except ValueError as error:  # MuJoCo's compiler: its message names no field of ours
            raise ValueError(f"design: MuJoCo refused the robot's model: "
                             f"{' '.join(str(error).split())}") from None
        self.data = mujoco.MjData(self.model)
        self._resolve_model()
        scale = self.scale
        self._si = (scale.time, scale.length, scale.velocity, scale.force)  # scaled -> SI
        self.force = self.scaled.force  # [scaled]
        self.contact_stiffness = robot.contact_stiffness  # [N/m], see robot.solref_for
        self.stop_stiffness = robot.axial_stiffness  # [N/m]
        # MjData's arrays, resolved once (each attribute access builds a new numpy view)
        d = self.data
        self.qpos, self.qvel, self.ctrl = d.qpos, d.qvel, d.ctrl
        self.qfrc_constraint, self.qfrc_actuator = d.qfrc_constraint, d.qfrc_actuator
        self._warning_counts = d.warning.number  # a live view of every warning's count

    def _resolve_model(self) -> None:
        """The named joints', actuators', equalities' and geoms' slots in the model, and the
        bodies' masses and offsets, looked up once for the step loops to index (a named lookup
        per step would cost more than the step)."""
        m = self.model
        self.leg_q = m.joint("leg_z").qposadr[0]
        self.leg_v = m.joint("leg_z").dofadr[0]
        self.stroke_q = m.joint("stroke").qposadr[0]
        self.stroke_v = m.joint("stroke").dofadr[0]
        self._push = m.actuator("push").id
        self._brake = m.actuator("brake").id
        self._lock = m.equality("lock").id
        self._hold = m.equality("hold").id
        self._foot = m.geom("foot").id
        self._ground = m.geom("ground").id
        self.m_body = float(m.body("body").mass[0])  # [scaled]
        self.m_leg = float(m.body("leg").mass[0])  # [scaled]
        self.l_acc = float(m.jnt_range[m.joint("stroke").id][1])  # [scaled]
        self.leg_com = float(m.body("leg").ipos[2])  # leg CoM above the foot
        self.body_offset = float(m.body("body").pos[2])  # body CoM above the foot at stroke 0
        self._body_share = self.m_body / (self.m_body + self.m_leg)  # of the total mass
        # the CoM above the foot at stroke 0
        self._com_offset = ((1.0 - self._body_share) * self.leg_com
                            + self._body_share * self.body_offset)

    # --- named readouts, scaled units -----------------------------------------------------
    # From the joint state and the constraint and actuator forces, which every step computes
    # anyway, rather than MuJoCo sensors (subtreecom, jointactuatorfrc): a sensor is evaluated
    # at every step, and the loop reads these at a few steps in a hundred; each readout here
    # is exact for this two-body, two-joint model.

    def time(self) -> float:
        """Sim time [scaled]."""
        return self.data.time

    def timestep(self) -> float:
        """The step MuJoCo takes now [scaled]: fine, flight, mid-stroke or a shortened one."""
        return self.model.opt.timestep

    def stroke(self) -> float:
        """How far the body is up its stroke [scaled]: 0 crouched, l_acc at the end stop."""
        return float(self.qpos[self.stroke_q])

    def stroke_speed(self) -> float:
        """The stroke's speed, body relative to leg [scaled]; > 0 opening."""
        return float(self.qvel[self.stroke_v])

    def leg_height(self) -> float:
        """The foot's height above the ground [scaled]."""
        return float(self.qpos[self.leg_q])

    def leg_speed(self) -> float:
        """The leg's vertical speed [scaled]; > 0 up."""
        return float(self.qvel[self.leg_v])

    def body_speed(self) -> float:
        """The body's vertical speed over the ground [scaled]: the leg's and the stroke's."""
        return float(self.qvel[self.leg_v] + self.qvel[self.stroke_v])

    def _com_of(self, z_foot: float, q: float, v_foot: float, v_q: float) -> tuple[float, float]:
        """Centre-of-mass height and velocity [scaled] from the joint coordinates: the
        mass-weighted mean of the leg's CoM (leg_com above the foot) and the body's
        (body_offset + q above it)."""
        return z_foot + self._com_offset + self._body_share * q, v_foot + self._body_share * v_q

    def com(self) -> tuple[float, float]:
        """Centre-of-mass height and velocity [scaled], from the joint state and body masses."""
        qpos, qvel = self.qpos.tolist(), self.qvel.tolist()
        return self._com_of(qpos[self.leg_q], qpos[self.stroke_q], qvel[self.leg_v],
                            qvel[self.stroke_v])

    def ground_force(self) -> float:
        """Normal force of the ground on the foot [scaled]: the constraint force on leg_z."""
        return float(self.qfrc_constraint[self.leg_v])

    def leg_force(self) -> float:
        """Compressive force in the leg column [scaled] (see _column_load)."""
        constraint = self.qfrc_constraint.tolist()
        return _column_load(constraint[self.leg_v], self._pressing(),
                            constraint[self.stroke_v])

    def _pressing(self) -> float:
        """What the actuator presses on the column's top [scaled]: its force, less what spins
        a motor's rotor (the stroke's armature times its acceleration), which stays in the
        motor."""
        push = float(self.qfrc_actuator[self.stroke_v])
        if self.scaled.armature > 0.0:
            push -= self.scaled.armature * float(self.data.qacc[self.stroke_v])
        return push

    def sample(self, phase: Phase) -> Sample:
        """The current state in SI units.

        This runs at every state sample (1 kHz of sim time by default, every dozen steps), so
        it reads each MjData array once and scales with the factors of `_si`."""
        qpos, qvel = self.qpos.tolist(), self.qvel.tolist()
        constraint, actuator = self.qfrc_constraint.tolist(), self.qfrc_actuator.tolist()
        z_foot, q = qpos[self.leg_q], qpos[self.stroke_q]
        v_foot, v_q = qvel[self.leg_v], qvel[self.stroke_v]
        ground, push = constraint[self.leg_v], actuator[self.stroke_v]
        pressing = self._pressing() if self.scaled.armature > 0.0 else push
        z_com, v_com = self._com_of(z_foot, q, v_foot, v_q)
        time_unit, length, velocity, force = self._si
        return Sample(self.data.time * time_unit, phase,
                      (z_foot + self.body_offset + q) * length, (v_foot + v_q) * velocity,
                      z_foot * length, v_foot * velocity, q * length, v_q * velocity,
                      z_com * length, v_com * velocity, ground * force,
                      _column_load(ground, pressing, constraint[self.stroke_v]) * force,
                      push * force)

    def push(self, on: bool) -> None:
        """The actuator pushes the body along the stroke with its force F, or not at all; a
        motor (robot._add_motor) at its full voltage, or switched off (open circuit)."""
        if self.scaled.speed_slope > 0.0:
            self.ctrl[self._push] = 1.0 if on else 0.0
            self.model.actuator_biasprm[self._push][2] = -self.scaled.speed_slope if on else 0.0
        else:
            self.ctrl[self._push] = self.force if on else 0.0

    def place(self, leg_height: float, stroke: Optional[float] = None) -> tuple[float, float]:
        """The foot put at leg_height [l], still, and where `stroke` is given the body at that
        stroke [l], still too; the accelerations of leg_z and stroke there [g], MuJoCo's
        forward dynamics (statics.py finds a rest with them)."""
        self.qpos[self.leg_q], self.qvel[self.leg_v] = leg_height, 0.0
        if stroke is not None:
            self.qpos[self.stroke_q], self.qvel[self.stroke_v] = stroke, 0.0
        mujoco.mj_forward(self.model, self.data)
        qacc = self.data.qacc
        return float(qacc[self.leg_v]), float(qacc[self.stroke_v])

    def take_commands(self) -> None:
        """The stroke handed to an outside controller (controlled.py): the brake off, `push`
        at no force until the first command; a motor's back-EMF on (command_stroke)."""
        self.ctrl[self._brake] = 0.0
        self.model.actuator_biasprm[self._brake][2] = 0.0
        self.ctrl[self._push] = 0.0
        if self.scaled.speed_slope > 0.0:
            self.model.actuator_biasprm[self._push][2] = -self.scaled.speed_slope

    def command_stroke(self, force: float) -> bool:
        """An outside controller's stroke force [scaled] for the next control period, within
        what the actuator gives: +-F for the ideal one. A motor's driver, as an effort
        command's, sets its current: the force's size, at most the current limit, MuJoCo's
        force range; the full supply voltage behind it, in the force's direction, so that the
        back-EMF takes over where the speed leaves the motor less than that (MuJoCo's force
        is then the motor's at full voltage, step by step). Whether the command was beyond
        what the actuator gives now, and applied at that limit."""
        scaled = self.scaled
        if scaled.speed_slope <= 0.0:
            self.ctrl[self._push] = min(max(force, -self.force), self.force)
            return abs(force) > self.force
        direction = 1.0 if force > 0.0 else -1.0 if force < 0.0 else 0.0
        size = min(abs(force), self.force)
        self.ctrl[self._push] = direction
        self.model.actuator_forcerange[self._push] = [-size, size]
        at_full_voltage = scaled.stall_force - direction * scaled.speed_slope * self.stroke_speed()
        return abs(force) > min(self.force, at_full_voltage)

    def push_bound(self) -> float:
        """The most the push can give from now to the catch [scaled], for the step schedule:
        F; a motor's force only falls as the stroke speeds up, so its force at this speed."""
        if self.scaled.speed_slope <= 0.0:
            return self.force
        speed = max(float(self.qvel[self.stroke_v]), 0.0)
        return min(self.force, self.scaled.stall_force - self.scaled.speed_slope * speed)

    def stroke_accel_bound(self) -> float:
        """The most the stroke can accelerate from now to the catch with the leg standing
        [scaled]: the push's bound against the body's weight, over the body and the rotor."""
        if self.scaled.armature == 0.0:  # the ideal actuator's, as it always was computed
            return self.push_bound() / self.m_body - 1.0
        return (self.push_bound() - self.m_body) / self.scaled.stroke_mass

    def actuator_force(self) -> float:
        """The actuators' force along the stroke [scaled]."""
        return float(self.qfrc_actuator[self.stroke_v])

    def set_contact(self, stroke_held: bool) -> None:
        """Re-tune the ground contact so that it is the same spring and damper under the leg
        alone (the stroke free) as under the whole robot (the stroke held by its end stop or
        the lock): MuJoCo's contact is tuned by the mass it moves (robot.GroundContact)."""
        solref = self.contact.solref(self.m_leg, self.m_body, stroke_held)
        self.model.geom_solref[self._foot] = solref
        self.model.geom_solref[self._ground] = solref

    def use_fine_rk4(self) -> None:
        """RK4 at the fine timestep: in the air, where the stop still rings after the catch."""
        self.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4

    def use_flight_steps(self, flight: bool) -> None:
        """RK4 at the flight timestep (coarse free flight), or Euler at the fine one (on the
        ground and at impacts; the fine flight steps and the held-leg steps are RK4 too)."""
        opt = self.model.opt
        if flight:
            opt.integrator, opt.timestep = mujoco.mjtIntegrator.mjINT_RK4, self.flight_dt
        else:
            opt.integrator, opt.timestep = mujoco.mjtIntegrator.mjINT_EULER, self.dt

    def time_to_touchdown(self) -> float:
        """Scaled time until the foot reaches the ground on its present ballistic path."""
        z, v = float(self.qpos[self.leg_q]), float(self.qvel[self.leg_v])
        return v + math.sqrt(v * v + 2.0 * max(z, 0.0))  # g = 1 in scaled units

    def brake_stroke(self, gain: float, hold: float) -> None:
        """Push off; the brake damps the stroke: force hold - gain * stroke velocity, within
        +-F [scaled: hold a force, gain a force per velocity]."""
        self.push(False)
        self.ctrl[self._brake] = hold
        self.model.actuator_biasprm[self._brake][2] = -gain

    def lock_stroke(self, at: Optional[float] = None) -> None:
        """Switch on the equality that holds the stroke at `at` [scaled], or where it is now."""
        self.model.eq_data[self._lock][0] = self.stroke() if at is None else at
        self.data.eq_active[self._lock] = 1

    def hold_leg(self, dt: Optional[float] = None) -> None:
        """Hold the leg where it is (the equality `hold`), with RK4 steps of dt [scaled], or of
        mid_stroke_dt."""
        self.model.eq_data[self._hold][0] = float(self.qpos[self.leg_q])
        self.data.eq_active[self._hold] = 1
        self.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        self.model.opt.timestep = self.mid_stroke_dt if dt is None else dt

    def release_leg(self) -> None:
        """The leg back on the ground contact alone, with the fine Euler steps, where the
        hold took it: the hold gives under its load by what the coarse steps leave of its
        stiffness (2.2e-7 l at 0.1 m, m^ = 20, J^ = 0.05), and the contact, let go with that
        much more penetration, would kick the leg up at 1.24 times the stroke's load."""
        self.qpos[self.leg_q] = self.model.eq_data[self._hold][0]
        self.qvel[self.leg_v] = 0.0
        self.data.eq_active[self._hold] = 0
        self.use_flight_steps(False)

    def unlock_stroke(self) -> None:
        """Switch the lock off: the stroke is free between its stops again."""
        self.data.eq_active[self._lock] = 0

    def check_finite(self) -> None:
        """Raise Diverged on a MuJoCo warning or a non-finite state."""
        counts = self._warning_counts.tolist()
        if any(counts):
            name = WARNING_NAMES.get(next(i for i, n in enumerate(counts) if n), "unknown")
            raise Diverged(f"MuJoCo warning {name} at t = "
                           f"{self.data.time * self.scale.time:.6g} s")
        if not all(map(math.isfinite, self.qpos.tolist() + self.qvel.tolist())):
            raise Diverged("non-finite state")


# --- the timestep policy, of a JumpSimulation being built ------------------------------

def _fine_timestep(sim: "JumpSimulation") -> float:
    """The fine timestep [scaled]: the configured one, or the policy's from the robot's
    time scales; ValueError where the policy's would be below MIN_TIMESTEP."""
    config = sim.config
    if config.timestep > 0.0:
        return config.timestep / sim.scale.time
    ts = sim.time_scales
    # a damping ratio above 1 shortens the solref time constant (robot.solref_for)
    dt = min(ts.stop / (STEPS_PER_STOP_TIME * max(1.0, config.damping_ratio)),
             ts.stroke / STEPS_PER_STROKE, ts.fall / STEPS_PER_FALL_TIME,
             _foot_time(sim.scaled, sim.contact) / STEPS_PER_STOP_TIME)
    if not dt >= MIN_TIMESTEP:
        raise ValueError(
            f"timestep: this robot's time scales (stroke {ts.stroke * sim.scale.time:.3g}"
            f" s, end stop {ts.stop * sim.scale.time:.3g} s) need a timestep below "
            f"{MIN_TIMESTEP * sim.scale.time:.3g} s; check the design's force and masses")
    return dt


def _flight_timestep(sim: "JumpSimulation") -> float:
    """The free-flight timestep [scaled]: the configured one, or the policy's (at most a
    sample period); never below the fine timestep sim.dt."""
    config = sim.config
    if config.flight_timestep > 0.0:
        flight_dt = config.flight_timestep / sim.scale.time
    else:
        flight_dt = sim.time_scales.fall / FLIGHT_STEPS_PER_FALL_TIME
        if config.sample_period > 0.0:
            flight_dt = min(flight_dt, config.sample_period / sim.scale.time)
    return max(flight_dt, sim.dt)


def _mid_stroke_timestep(sim: "JumpSimulation") -> float:
    """The RK4 timestep of the middle of the stroke [scaled], a fraction of the stroke time;
    0 where it is not used: a timestep was given, or it would not be much larger than the
    fine steps sim.dt. Not bound to the sample period, so that what a run measures does
    not depend on it: a state sample there comes with the step after it."""
    # Not with a foot either: the hold gives under its load by what the coarse steps leave
    # of its stiffness, which the column's hard contact covers, but a foot's pad, carrying
    # its load as a spring, does not (under the hold its leg sinks some 6 times the pad's
    # static deflection).
    if sim.config.timestep > 0.0 or sim.robot.has_foot:
        return 0.0
    mid = min(sim.time_scales.stroke / MID_STROKE_STEPS,
              MID_STROKE_CONTACT_TIMES * sim.time_scales.contact)
    return mid if mid >= 4.0 * sim.dt else 0.0
