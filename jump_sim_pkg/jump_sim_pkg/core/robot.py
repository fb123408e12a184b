"""The MuJoCo model of a designed two-mass jumping robot, pure MuJoCo, no ROS.

The model is built in scaled units so that robots from 1 cm (masses ~1e-6 kg) to metres are
all O(1) numbers for the solver, far above mjMINVAL: length unit = leg length l [m], mass unit =
total mass M [kg], time unit = sqrt(l / g) [s]; hence gravity = 1 and force unit = M g [N].
`Scale` converts between these units and SI; nothing else of the design enters the physics.

The robot: a ground plane; the leg, a column of length l and diameter d carrying m_l on a
vertical slide joint `leg_z`, touching the ground with its foot; the body m_b on the prismatic
joint `stroke` (travel l_acc) on top of it, driven by the motor `push` along the stroke. The
joint limits of `stroke` are the end stops: the upper one catches the leg at full stroke, the
lower one holds the crouched body. Ground contact and end stops are stiff, critically damped
springs whose stiffness is the leg's axial stiffness E A / l (A = pi d^2 / 4): the leg column is
what deflects when the foot strikes the ground or the body hits a stop. With a foot (a pad of
stiffness k_foot) the ground contact is the column in series with the pad, a linear
spring-damper of the foot's damping ratio (GroundContact).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco

from jump_design_pkg.motor import stroke_time
from jump_sim_pkg.core.geometry import (BODY_BOX, BODY_HALF_SIZE, FOOT_RADIUS, drawn_column_radius,
                                        principal_inertias)

# Impedance of every soft constraint (solimp d0 = dwidth): MuJoCo's force-to-stiffness factor.
CONSTRAINT_IMPEDANCE = 0.99  # [-]
# Impedance of the leg's hold in mid-stroke: as hard as MuJoCo allows (mjMAXIMP), since its
# steps are too coarse for its stiffness (MuJoCo softens it to 2 steps' time constant) and
# the leg must not sink under the load while it is held.
HOLD_IMPEDANCE = [0.9999, 0.9999, 0.001, 0.5, 2.0]  # [-]
@dataclasses.dataclass(frozen=True)
class RobotSpec:
    """The physical robot to simulate, SI units (from a design)."""

    leg_length: float  # l [m]
    stroke: float  # l_acc [m]
    leg_diameter: float  # d [m]
    body_mass: float  # m_b [kg]
    leg_mass: float  # m_l [kg]
    force: float  # actuator force F [N] (before force_scale)
    axial_stiffness: float  # leg axial stiffness E A / l [N/m]
    gravity: float  # g [m/s^2]
    # A compliant pad under the foot, in series with the column: its stiffness [N/m] (0: no
    # foot, the column strikes the rigid ground) and the damping ratio of the ground contact
    # it makes (on the mass that strikes) [-].
    foot_stiffness: float = 0.0
    foot_damping_ratio: float = 1.0
    # A DC motor through a transmission instead of the ideal force (all three 0: the ideal
    # actuator). Its force at stroke speed v is min(force, motor_stall_force - motor_speed_slope
    # v), `force` being its peak (the current limit, or the stall force); the rotor is the
    # stroke's armature, eta J N^2. Figures of jump_design_pkg.motor.Motor at a ratio (driven_by).
    motor_stall_force: float = 0.0  # eta N K V / R [N]
    motor_speed_slope: float = 0.0  # eta N^2 K^2 / R [N s/m]
    motor_armature: float = 0.0  # eta J N^2 [kg]

    @classmethod
    def of_design(cls, design) -> "RobotSpec":
        """The physical robot of a scalar design of the library (jump_design_pkg.model.Design)."""
        return cls(leg_length=float(design.l), stroke=float(design.l_acc),
                   leg_diameter=float(design.d), body_mass=float(design.m_b),
                   leg_mass=float(design.m_l), force=float(design.F),
                   axial_stiffness=float(design.k_leg), gravity=float(design.constants.g),
                   foot_stiffness=float(design.constants.k_foot),
                   foot_damping_ratio=float(design.constants.zeta_foot))

    def driven_by(self, motor, ratio: float) -> "RobotSpec":
        """This robot with its stroke driven by a jump_design_pkg.motor.Motor at `ratio` [rad/m]
        (the design's force F gives way to the motor's)."""
        return dataclasses.replace(
            self, force=float(motor.peak_force(ratio)),
            motor_stall_force=float(motor.stall_force(ratio)),
            motor_speed_slope=float(motor.speed_slope(ratio)),
            motor_armature=float(motor.reflected_inertia(ratio)))

    @property
    def has_foot(self) -> bool:
        return self.foot_stiffness > 0.0

    @property
    def has_motor(self) -> bool:
        return self.motor_speed_slope > 0.0

    @property
    def contact_stiffness(self) -> float:
        """Stiffness of the ground contact [N/m]: the column's, in series with the foot's."""
        if not self.has_foot:
            return self.axial_stiffness
        return 1.0 / (1.0 / self.axial_stiffness + 1.0 / self.foot_stiffness)

    def check(self) -> None:
        """Raise ValueError naming the first field that is not finite and positive (the foot's
        stiffness may be 0: no foot)."""
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            least_ok = (0.0 if field.name in _MAY_BE_ZERO else math.nextafter(0.0, 1.0))
            if not (isinstance(value, float) and math.isfinite(value) and value >= least_ok):
                bound = ">= 0" if least_ok == 0.0 else "> 0"
                raise ValueError(f"{field.name}: must be a finite number {bound}, got {value!r}")
        if self.has_motor and not self.motor_stall_force > 0.0:
            raise ValueError("motor_stall_force: a motor's must be > 0, got "
                             f"{self.motor_stall_force!r}")
        if not (math.isfinite(self.contact_stiffness) and self.contact_stiffness > 0.0):
            raise ValueError(f"foot_stiffness: {self.foot_stiffness!r} is too small to make a "
                             "contact of (0, or a stiffness the leg's is not 1e300 times)")


# RobotSpec fields whose 0 means none: no foot, the ideal actuator.
_MAY_BE_ZERO = ("foot_stiffness", "motor_stall_force", "motor_speed_slope", "motor_armature")


@dataclasses.dataclass(frozen=True)
class Scale:
    """Scaled units of one robot: length l, mass M, time sqrt(l/g)."""

    length: float  # [m]
    mass: float  # [kg]
    time: float  # [s]

    @classmethod
    def of(cls, robot: RobotSpec) -> "Scale":
        return cls(length=robot.leg_length, mass=robot.body_mass + robot.leg_mass,
                   time=math.sqrt(robot.leg_length / robot.gravity))

    @classmethod
    def si(cls) -> "Scale":
        """Metres, kilograms, seconds: the units of an exported model."""
        return cls(length=1.0, mass=1.0, time=1.0)

    @property
    def velocity(self) -> float:  # [m/s]
        return self.length / self.time

    @property
    def force(self) -> float:  # [N]
        return self.mass * self.length / self.time ** 2

    @property
    def stiffness(self) -> float:  # [N/m]
        return self.force / self.length


@dataclasses.dataclass(frozen=True)
class ScaledRobot:
    """The robot's physical figures in scaled units (see Scale): what MuJoCo is given."""

    body_mass: float  # m_b / M
    leg_mass: float  # m_l / M
    stroke: float  # l_acc / l
    radius: float  # d / (2 l)
    stiffness: float  # E A / l over M g / l
    contact_stiffness: float  # RobotSpec.contact_stiffness over M g / l
    force: float  # force_scale F / (M g): the motor's peak force with a motor
    # the motor's (0: the ideal actuator): stall force over M g, force per stroke speed over
    # M g / sqrt(g l), rotor's armature over M
    stall_force: float = 0.0
    speed_slope: float = 0.0
    armature: float = 0.0

    @classmethod
    def of(cls, robot: RobotSpec, force_scale: float,
           scale: "Scale | None" = None) -> "ScaledRobot":
        """The robot in the units of `scale` (default: its own, Scale.of)."""
        scale = Scale.of(robot) if scale is None else scale
        return cls(body_mass=robot.body_mass / scale.mass, leg_mass=robot.leg_mass / scale.mass,
                   stroke=robot.stroke / scale.length,
                   radius=0.5 * robot.leg_diameter / scale.length,
                   stiffness=robot.axial_stiffness / scale.stiffness,
                   contact_stiffness=robot.contact_stiffness / scale.stiffness,
                   force=force_scale * robot.force / scale.force,
                   stall_force=force_scale * robot.motor_stall_force / scale.force,
                   speed_slope=(force_scale * robot.motor_speed_slope * scale.velocity
                                / scale.force),
                   armature=robot.motor_armature / scale.mass)

    @property
    def reduced_mass(self) -> float:
        """The mass behind the end stop: body and leg against each other."""
        return self.body_mass * self.leg_mass / (self.body_mass + self.leg_mass)

    @property
    def stop_mass(self) -> float:
        """The stroke's own inertia against the stop: the reduced mass and the rotor's
        armature, which spins with the stroke and stops with it."""
        return self.reduced_mass + self.armature

    @property
    def stroke_mass(self) -> float:
        """What the push accelerates with the leg standing: the body and the rotor."""
        return self.body_mass + self.armature


@dataclasses.dataclass(frozen=True)
class TimeScales:
    """Time constants of one robot in scaled time units, from which the timestep is chosen."""

    stop: float  # end stop: sqrt(reduced mass / K)
    contact: float  # ground contact of the whole robot: sqrt(M / K)
    stroke: float  # stroke time of the body under the net actuator force
    fall: float  # 1 = sqrt(l / g)

    @classmethod
    def of(cls, r: "ScaledRobot") -> "TimeScales":
        """The time constants of a robot in its scaled units."""
        net = r.force - r.body_mass  # net force on the body; its weight is m_b in these units
        stroke = math.sqrt(2.0 * r.stroke * r.stroke_mass / net) if net > 0 else 1.0
        if r.speed_slope > 0.0 and net > 0:  # a motor's force falls with speed: its stroke
            stroke = float(stroke_time(r.force, r.stall_force, r.speed_slope, r.stroke_mass,
                                       r.body_mass, r.stroke))
        return cls(stop=math.sqrt(r.stop_mass / r.stiffness),
                   contact=math.sqrt(1.0 / r.contact_stiffness), stroke=stroke, fall=1.0)


# A soft constraint of impedance d moves the constrained coordinate by d times its reference
# spring-damper and (1 - d) times the free motion: of a constant load pressing on it, the
# fraction d passes at once, as through a rigid support, and only the rest loads the spring.
# The column on rigid ground is such a hard contact (CONSTRAINT_IMPEDANCE): its compliance shows
# in impacts, not as a static deflection. A foot is a pad that deflects under its load and
# stores the energy, a linear spring-damper: its contact takes the smallest impedance MuJoCo
# allows (mjMINIMP), so that 3e-4 of a load bypasses the spring (contact_mass_ratio of it).
FOOT_IMPEDANCE = 1e-4  # [-]


def solimp_of(impedance: float) -> list[float]:
    """MuJoCo solimp of a constant impedance d (d0 = dwidth): the same blend at any depth."""
    return [impedance, impedance, 0.001, 0.5, 2.0]


def contact_mass_ratio(impedance: float) -> float:
    """How much stronger MuJoCo's contact acts than its solref says [-]. MuJoCo blends a soft
    constraint with the free motion by the impedance d only where its estimate of the
    constraint's inverse mass is exact. For a contact it uses the body's translational inverse
    mass averaged over three axes, a third of the true one for a body that moves only along z;
    the blend is then 3d/(2d + 1), and the spring and damper act stronger by q = 3/(2d + 1)
    (with d = 0.99: 0.67 % on the spring, 0.34 % on the damping ratio). Joint limits and
    equalities on a joint use the joint's own inverse mass: q = 1."""
    return 3.0 / (2.0 * impedance + 1.0)


CONTACT_MASS_RATIO = contact_mass_ratio(CONSTRAINT_IMPEDANCE)  # [-]


@dataclasses.dataclass(frozen=True)
class GroundContact:
    """The ground contact's stiffness [scaled], damping ratio and impedance: the column's hard
    contact, or the foot's pad (FOOT_IMPEDANCE) at the series stiffness."""

    stiffness: float
    damping_ratio: float
    impedance: float

    @classmethod
    def of(cls, r: "ScaledRobot", robot: RobotSpec, damping_ratio: float) -> "GroundContact":
        """damping_ratio: the simulation's, for the hard contact without a foot."""
        if robot.has_foot:
            return cls(r.contact_stiffness, robot.foot_damping_ratio, FOOT_IMPEDANCE)
        return cls(r.contact_stiffness, damping_ratio, CONSTRAINT_IMPEDANCE)

    @property
    def solimp(self) -> list[float]:
        return solimp_of(self.impedance)

    @property
    def is_pad(self) -> bool:
        """A foot's pad (a spring under a load), not the column's hard contact."""
        return self.impedance == FOOT_IMPEDANCE

    def solref(self, leg_mass: float, body_mass: float, stroke_held: bool) -> list[float]:
        """solref_for() this contact under the leg alone (the stroke free: the body acts on
        the leg through the actuator only) or under the whole robot, the stroke held by a hard
        constraint (an end stop or the lock) [scaled masses]."""
        if not stroke_held:
            return solref_for(leg_mass, self.stiffness, self.damping_ratio,
                              contact_mass_ratio(self.impedance))
        return solref_for(leg_mass + body_mass, self.stiffness, self.damping_ratio,
                          held_contact_mass_ratio(self.impedance, leg_mass, body_mass))

    def crouched_solref(self, leg_mass: float, body_mass: float) -> list[float]:
        """The contact's solref from the crouch through the stroke (robot.build_spec). A
        foot's: held (the body rests on its lower stop), re-tuned as the stroke frees and
        holds it (JumpSimulation.set_contact), since the pad's static deflection is the
        spring's. The column's hard contact: on the whole robot's mass with the single-body
        ratio throughout, as every figure of the paper's designs was measured with; it passes
        nearly all of a load at once, so its tuning shows only in impacts."""
        if self.is_pad:
            return self.solref(leg_mass, body_mass, stroke_held=True)
        return solref_for(leg_mass + body_mass, self.stiffness, self.damping_ratio,
                          contact_mass_ratio(self.impedance))


def held_contact_mass_ratio(impedance: float, leg_mass: float, body_mass: float) -> float:
    """contact_mass_ratio() of the ground contact while a hard constraint (CONSTRAINT_IMPEDANCE)
    holds the stroke: an end stop or the lock [-].

    MuJoCo solves the two constraints together: with A their inverse inertia in (leg_z,
    stroke) and R its regularisation (from its estimates of each one's inverse mass, the leg
    body's for the contact, the stroke joint's for the other), the forces are (A + R)^-1 times
    the reference accelerations. The contact's damper force at a strike, when the stroke
    constraint is still at rest, is [(A + R)^-1]_00 B v, where an ideal one is M B v: so it
    acts q = [(A + R)^-1]_00 / (d M) times as strongly as solref says for the whole robot's
    mass M. A light leg under a heavy body makes A nearly singular, and R then matters (q =
    0.80 for the hard contact at m^ = 20); for a foot's soft contact q is 3 m_l / M nearly.
    """
    m_l, m_b = leg_mass, body_mass
    total = m_l + m_b
    a_leg, a_cross, a_stroke = 1.0 / m_l, -1.0 / m_l, total / (m_b * m_l)
    r_contact = (1.0 - impedance) / impedance * a_leg / 3.0  # the body's mean of three axes
    r_stroke = (1.0 - CONSTRAINT_IMPEDANCE) / CONSTRAINT_IMPEDANCE * a_stroke
    det = (a_leg + r_contact) * (a_stroke + r_stroke) - a_cross * a_cross
    return (a_stroke + r_stroke) / det / (impedance * total)


def solref_for(effective_mass: float, stiffness: float, damping_ratio: float,
               mass_ratio: float = 1.0) -> list[float]:
    """MuJoCo solref (time constant, damping ratio) giving a spring of force stiffness K and
    damping ratio zeta on a mass m.

    MuJoCo's soft constraints are mass-normalised: solref (tau, zeta) gives the constraint rows
    K = 1/(d tau zeta)^2 and B = 2/(d tau) (d = the impedance, constant here) and the reference
    acceleration -B v - K d r; blended with the free motion by d, the constrained motion is a
    spring of stiffness m/(tau zeta)^2 with damping ratio zeta on the effective mass m behind
    the constraint (test_jump_core measures both to 0.1 %). So tau = sqrt(m / K) / zeta; where
    MuJoCo's blend is q times stronger (mass_ratio, CONTACT_MASS_RATIO), the spring is q times
    stiffer and the ratio sqrt(q) times higher, undone by tau = q sqrt(m / K) / zeta and
    zeta / sqrt(q).
    """
    q = mass_ratio
    return [q * math.sqrt(effective_mass / stiffness) / damping_ratio,
            damping_ratio / math.sqrt(q)]


def build_model(robot: RobotSpec, force_scale: float, timestep: float,
                damping_ratio: float = 1.0,
                scaled: "ScaledRobot | None" = None) -> mujoco.MjModel:
    """Compile the robot's MuJoCo model in scaled units with the given timestep [scaled];
    `scaled` is ScaledRobot.of(robot, force_scale) where the caller has it."""
    return build_spec(robot, force_scale, timestep, damping_ratio, scaled=scaled).compile()


def build_spec(robot: RobotSpec, force_scale: float, timestep: float,
               damping_ratio: float = 1.0, units: "Scale | None" = None,
               scaled: "ScaledRobot | None" = None) -> mujoco.MjSpec:
    """The robot's MuJoCo model as an MjSpec, in the robot's scaled units (default) or in
    `units` (Scale.si() for an export): every length, mass, time and force is divided by its
    unit, so the physics is the same in any of them. `scaled`: the robot in those units
    (ScaledRobot.of(robot, force_scale, units)) where the caller has it."""
    robot.check()
    units = Scale.of(robot) if units is None else units
    r = ScaledRobot.of(robot, force_scale, units) if scaled is None else scaled
    length = robot.leg_length / units.length  # the leg, in these units (1 when scaled)
    gravity = robot.gravity / (units.length / units.time ** 2)
    # the crouched robot, all of it, rests on the ground contact
    contact = GroundContact.of(r, robot, damping_ratio)
    ground_solref = contact.crouched_solref(r.leg_mass, r.body_mass)
    stop_solref = solref_for(r.stop_mass, r.stiffness, damping_ratio)

    spec = mujoco.MjSpec()
    spec.modelname = "two_mass_jumper"
    _set_options(spec, timestep, gravity)
    _add_surroundings(spec.worldbody, length, ground_solref, contact.solimp)
    inertia_unit = units.mass * units.length ** 2  # [kg m^2]
    inertias = {part: [i / inertia_unit for i in values] for part, values in
                principal_inertias(robot.leg_mass, robot.body_mass, robot.leg_length,
                                   robot.leg_diameter).items()}
    leg = _add_leg(spec.worldbody, r, length, ground_solref, contact.solimp, inertias["leg"])
    _add_body(leg, r, length, stop_solref, inertias["body"])
    _add_controls(spec, r, damping_ratio, stop_solref)
    return spec


def _set_options(spec: mujoco.MjSpec, timestep: float, gravity: float) -> None:
    """The model's physics options (timestep [units], gravity [units], integrator, solver) and
    offscreen size: what every step is computed with, chosen for speed at the same result."""
    spec.option.timestep = timestep
    spec.option.gravity = [0.0, 0.0, -gravity]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    # CG: at most three constraints (contact, one stop, the lock), where it meets the tolerance
    # with fewer operations than Newton, 8 % less a step here. Over the 36 designs of
    # bench/sim_accuracy.py, both landings, it agreed with Newton to 6e-10 in h_max and e_los,
    # 1e-6 in the stroke load and 5e-8 in the landing load, with the same step counts.
    spec.option.solver = mujoco.mjtSolver.mjSOL_CG
    spec.option.iterations = 100
    spec.option.tolerance = 1e-12
    # One island (two slide joints in one chain): discovering islands every step is all cost,
    # 10 % of a step here (bench/), and solving the system whole gives the same result.
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_ISLAND
    spec.visual.global_.offwidth = 1280  # [px]
    spec.visual.global_.offheight = 720  # [px]


def _add_surroundings(world: mujoco.MjsBody, length: float, ground_solref: list[float],
                      ground_solimp: list[float]) -> None:
    """The ground plane the foot strikes (the contact's solref and solimp), and the light and
    camera a rendering of the model sees it with; `length` is the leg's [units]."""
    world.add_geom(name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE,
                   size=[50.0 * length, 50.0 * length, 0.1 * length],
                   condim=1, solref=ground_solref, solimp=ground_solimp,
                   rgba=[0.75, 0.8, 0.85, 1])
    world.add_light(name="sun", pos=[0.0, -2.0 * length, 4.0 * length], dir=[0.0, 0.5, -1.0])
    world.add_camera(name="side", pos=[0.0, -4.5 * length, 1.6 * length],
                     xyaxes=[1, 0, 0, 0, 0.2, 1])


def _add_leg(world: mujoco.MjsBody, r: ScaledRobot, length: float, ground_solref: list[float],
             ground_solimp: list[float], inertia: list[float]) -> mujoco.MjsBody:
    """The leg on its vertical slide `leg_z`: its mass and principal inertias [units], the
    foot that touches the ground (the contact's solref and solimp) and the drawn column;
    `length` is the leg's [units]."""
    m_l = r.leg_mass
    foot = FOOT_RADIUS * length
    leg = world.add_body(name="leg", pos=[0.0, 0.0, 0.0])
    leg.explicitinertial = True
    leg.mass = m_l
    leg.ipos = [0.0, 0.0, 0.5 * length]
    leg.inertia = inertia
    leg.add_joint(name="leg_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
    leg.add_geom(name="foot", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                 size=[foot, 0.0, 0.0], pos=[0.0, 0.0, foot], condim=1,
                 solref=ground_solref, solimp=ground_solimp, rgba=[0.55, 0.55, 0.6, 1])
    leg.add_geom(name="column", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                 fromto=[0.0, 0.0, foot, 0.0, 0.0, length],
                 size=[drawn_column_radius(r.radius, length), 0.0, 0.0], contype=0,
                 conaffinity=0, rgba=[0.35, 0.6, 1.0, 1])
    return leg


def _add_body(leg: mujoco.MjsBody, r: ScaledRobot, length: float,
              stop_solref: list[float], inertia: list[float]) -> None:
    """The body on top of the leg (its mass and principal inertias [units]), on the prismatic
    joint `stroke` whose limits are the end stops (stop_solref); `length` is the leg's
    [units]."""
    m_b = r.body_mass
    box = BODY_HALF_SIZE * length
    body = leg.add_body(name="body", pos=[0.0, 0.0, length + box])
    body.explicitinertial = True
    body.ipos = [0.0, 0.0, 0.0]  # set, so that an MJCF export writes the body's inertial
    body.mass = m_b
    body.inertia = inertia
    body.add_joint(name="stroke", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0],
                   range=[0.0, r.stroke], limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                   armature=r.armature,
                   solref_limit=stop_solref, solimp_limit=solimp_of(CONSTRAINT_IMPEDANCE))
    body.add_geom(name="body_box", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[half * box for half in BODY_BOX],
                  contype=0, conaffinity=0, rgba=[0.85, 0.35, 0.2, 1])


def _add_controls(spec: mujoco.MjSpec, r: ScaledRobot, damping_ratio: float,
                  stop_solref: list[float]) -> None:
    """What a jump switches on and off: the actuators `push` and `brake` on the stroke, within
    +-F, and the equalities `lock` (the stroke, at the end stops' stop_solref) and `hold` (the
    leg)."""
    force = r.force
    if r.speed_slope > 0.0:
        _add_motor(spec, r)
    else:  # the ideal actuator: ctrl is the force
        spec.add_actuator(name="push", target="stroke", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gear=[1.0, 0, 0, 0, 0, 0], ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                          ctrlrange=[-1.0001 * force, 1.0001 * force])
    # The landing brake: force = ctrl - gain * stroke velocity, within +-F (gain in biasprm[2],
    # set at touchdown), so MuJoCo runs the brake law inside its own steps.
    spec.add_actuator(name="brake", target="stroke", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gear=[1.0, 0, 0, 0, 0, 0], gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                      gainprm=[1.0] + [0.0] * 9, biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                      biasprm=[0.0] * 10, ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                      ctrlrange=[-1.0001 * force, 1.0001 * force],
                      forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE, forcerange=[-force, force])
    # Locks the stroke where it is for a rigid landing; its data[0] is set when switched on.
    spec.add_equality(name="lock", type=mujoco.mjtEq.mjEQ_JOINT, name1="stroke", active=False,
                      solref=stop_solref, solimp=solimp_of(CONSTRAINT_IMPEDANCE))
    # Holds the leg where it stands during the middle of the stroke (phases.Jump.mid_stroke), when
    # it rests on the ground under a constant load; its data[0] is set when switched on.
    spec.add_equality(name="hold", type=mujoco.mjtEq.mjEQ_JOINT, name1="leg_z", active=False,
                      solref=solref_for(r.body_mass + r.leg_mass, r.stiffness, damping_ratio),
                      solimp=HOLD_IMPEDANCE)


def _add_motor(spec: mujoco.MjSpec, r: ScaledRobot) -> None:
    """The DC motor as the actuator `push`: MuJoCo's general actuator with a fixed gain and an
    affine bias, force = stall_force ctrl - speed_slope v within +-force, ctrl the share of the
    supply voltage applied (1: full, jump.py). That is F(v) = eta N K min(i_max, (V - K N v)/R)
    exactly, the current limit as the force range. MuJoCo's dcmotor actuator models the same
    motor and more (inductance as an activation state, cogging, heating), which the prediction
    has not; this one adds no state. Built, it is a motor driven by a voltage share (ctrl 0:
    short-circuited, braking; -1: reversed, as an outside controller's driver may); a jump
    opens its circuit while it is off (JumpSimulation.push)."""
    spec.add_actuator(name="push", target="stroke", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gear=[1.0, 0, 0, 0, 0, 0], gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                      gainprm=[r.stall_force] + [0.0] * 9, biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                      biasprm=[0.0, 0.0, -r.speed_slope] + [0.0] * 7, ctrlrange=[-1.0, 1.0],
                      ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE, forcerange=[-r.force, r.force],
                      forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE)
