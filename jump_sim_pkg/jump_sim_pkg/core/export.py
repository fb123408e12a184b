"""A designed robot as files other tools open: MJCF (MuJoCo's viewer, your own scripts) from
the MjSpec the sim builds, and URDF (RViz, robot_state_publisher), both in SI units. Pure
MuJoCo and Python, no ROS."""

from __future__ import annotations

from xml.etree import ElementTree
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.outcome import SimConfig
from jump_sim_pkg.core.geometry import BODY_BOX, BODY_HALF_SIZE, principal_inertias
from jump_sim_pkg.core.robot import RobotSpec, Scale, build_spec
from jump_sim_pkg.core.spawn import PHYSICS_FIELDS

# Travel of the URDF's leg_z joint, which stands for the leg's free vertical motion (URDF has
# no free joint of one axis without limits) [leg lengths]: far above any rise the sim takes.
LEG_Z_TRAVEL = 2000.0  # [l]
# The ros2_control hardware the URDF names: mujoco_ros2_control's, for this MuJoCo model; a
# user on other hardware or another simulator names theirs.
ROS2_CONTROL_PLUGIN = "mujoco_ros2_control/MujocoSystem"

# Which spec field each numeric MJCF attribute is written from, by element: MuJoCo's writer
# gives every number 6 significant digits (an exported 0.4 m robot's total mass was 2.2e-6
# off), so the export writes them again from the spec, each to the last digit.
_SPEC_FIELDS = {
    "option": {"timestep": "timestep", "tolerance": "tolerance", "gravity": "gravity"},
    "body": {"pos": "pos"},
    "inertial": {"pos": "ipos", "mass": "mass", "diaginertia": "inertia"},
    "geom": {"size": "size", "pos": "pos", "solref": "solref", "solimp": "solimp"},
    "joint": {"range": "range", "armature": "armature", "solreflimit": "solref_limit",
              "solimplimit": "solimp_limit"},
    "equality": {"solref": "solref", "solimp": "solimp"},
    "general": {"ctrlrange": "ctrlrange", "forcerange": "forcerange", "gainprm": "gainprm",
                "biasprm": "biasprm", "gear": "gear"},
}


def mjcf(robot: RobotSpec, config: SimConfig = SimConfig()) -> str:
    """The sim's MuJoCo model of this robot in SI units, at the sim's fine timestep: the
    actuator `push` (ctrl = F pushes), the joints `leg_z` and `stroke` with the stroke's end
    stops, the ground contact and both of the leg's stiffness, E A / l. Every number as the
    sim has it (full precision), the bodies' inertias those of the URDF."""
    spec = si_spec(robot, config)
    return _in_full(spec.to_xml(), spec)


def si_spec(robot: RobotSpec, config: SimConfig = SimConfig()) -> mujoco.MjSpec:
    """The MJCF's MjSpec: the sim's model of the robot in SI units at its fine timestep."""
    timestep = JumpSimulation(robot, config).dt * Scale.of(robot).time  # [s]
    spec = build_spec(robot, config.force_scale, timestep, config.damping_ratio, Scale.si())
    # the masses are the design's: MJCF must not fill a body's inertial from its drawn geoms
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    return spec


def si_model(robot: RobotSpec) -> mujoco.MjModel:
    """The MJCF's model, compiled: what a world steps for a robot spawned from its design or
    its URDF (world.py), the same as for its MJCF."""
    return si_spec(robot).compile()


def _in_full(text: str, spec: mujoco.MjSpec) -> str:
    """MuJoCo's XML of `spec` with each number of _SPEC_FIELDS written from the spec in full.
    A number is replaced only where the spec's value rounds to what MuJoCo wrote (a value the
    compiler derived, such as a column's pos from its fromto, stays as written)."""
    root = ElementTree.fromstring(text)

    def visit(element: ElementTree.Element, parent_tag: str, body) -> None:
        kind, found = element.tag, None
        if element.tag == "option":
            found = spec.option
        elif element.tag == "inertial":
            found = body
        elif parent_tag == "equality":
            kind, found = "equality", spec.equality(element.get("name"))
        elif element.get("name") and element.tag in ("body", "geom", "joint", "general"):
            found = {"body": spec.body, "geom": spec.geom, "joint": spec.joint,
                     "general": spec.actuator}[element.tag](element.get("name"))
        for attribute, field in _SPEC_FIELDS.get(kind, {}).items():
            written = element.get(attribute)
            if found is None or written is None:
                continue
            shown = [float(x) for x in written.split()]
            full = np.atleast_1d(np.asarray(getattr(found, field), dtype=float))[:len(shown)]
            if len(full) == len(shown) and np.allclose(full, shown, rtol=1e-5, atol=0.0):
                element.set(attribute, " ".join(repr(float(x)) for x in full))
        for child in element:
            visit(child, element.tag, found if element.tag == "body" else body)

    visit(root, "", None)
    return ElementTree.tostring(root, encoding="unicode") + "\n"


def example_urdf() -> str:
    """URDF of the paper's example robot (J^ = 0.92, l = 1 m, m^ = 1.9): robot_state_publisher
    will not start without a robot_description, and the sim node sends each run's own."""
    from jump_design_pkg import model
    return urdf(RobotSpec.of_design(model.design_for_jump_rate(0.92, 1.9, 1.0)))


def urdf(robot: RobotSpec, name: str = "two_mass_jumper") -> str:
    """URDF of the robot: links `leg` (the column, m_l) and `body` (m_b, its box), joints
    `leg_z` (world to leg, vertical) and `stroke` (leg to body, 0 to l_acc, effort F), the
    names /joint_states uses, and a `<ros2_control>` block for the stroke (an effort command;
    position, velocity and effort states). Masses, centres of mass and inertias are the MJCF's
    (geometry.principal_inertias). `<jump_physics>` carries what URDF has no words for (the
    leg's axial stiffness, gravity, the foot, the motor), so that the sim can spawn this robot
    from its URDF (spawn.py); URDF readers pass over an element they do not know."""
    l, d = robot.leg_length, robot.leg_diameter
    half = BODY_HALF_SIZE * l  # [m]
    inertias = principal_inertias(robot.leg_mass, robot.body_mass, l, d)
    cylinder = f'<cylinder radius="{_f(d / 2.0)}" length="{_f(l)}"/>'
    box = f'<box size="{" ".join(_f(2.0 * size * half) for size in BODY_BOX)}"/>'
    physics = " ".join(f'{field}="{_f(getattr(robot, field))}"' for field in PHYSICS_FIELDS)
    return f"""<?xml version="1.0"?>
<robot name={quoteattr(name)}>
  <link name="world"/>
{_link("leg", robot.leg_mass, l / 2.0, inertias["leg"], cylinder)}
{_link("body", robot.body_mass, 0.0, inertias["body"], box)}
  <joint name="leg_z" type="prismatic">
    <parent link="world"/>
    <child link="leg"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="{_f(LEG_Z_TRAVEL * l)}" effort="0" velocity="1e6"/>
  </joint>
  <joint name="stroke" type="prismatic">
    <parent link="leg"/>
    <child link="body"/>
    <origin xyz="0 0 {_f(l + half)}"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="{_f(robot.stroke)}" effort="{_f(robot.force)}" velocity="1e6"/>
  </joint>
  <ros2_control name={quoteattr(name)} type="system">
    <hardware>
      <plugin>{ROS2_CONTROL_PLUGIN}</plugin>
    </hardware>
    <joint name="stroke">
      <command_interface name="effort">
        <param name="min">{_f(-robot.force)}</param>
        <param name="max">{_f(robot.force)}</param>
      </command_interface>
      <state_interface name="position"/>
      <state_interface name="velocity"/>
      <state_interface name="effort"/>
    </joint>
  </ros2_control>
  <jump_physics {physics}/>
</robot>
"""


def _f(x: float) -> str:
    """A number as a URDF attribute, to the last digit."""
    return repr(float(x))


def _link(name: str, mass: float, centre: float, inertia, geometry: str) -> str:
    """A URDF link: its mass, its centre of mass `centre` above its frame [m], its principal
    inertias (ixx, iyy, izz) [kg m^2] and its shape, drawn and colliding, centred there."""
    ixx, iyy, izz = inertia
    origin = f'<origin xyz="0 0 {_f(centre)}"/>'
    return f"""  <link name="{name}">
    <inertial>
      {origin}
      <mass value="{_f(mass)}"/>
      <inertia ixx="{_f(ixx)}" iyy="{_f(iyy)}" izz="{_f(izz)}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      {origin}
      <geometry>{geometry}</geometry>
    </visual>
    <collision>
      {origin}
      <geometry>{geometry}</geometry>
    </collision>
  </link>"""
