"""A designed robot as files other tools open: MJCF (MuJoCo's viewer, your own scripts) from
the MjSpec the sim builds, and URDF (RViz, robot_state_publisher), both in SI units. Pure
MuJoCo and Python, no ROS."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import mujoco

from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.outcome import SimConfig
from jump_sim_pkg.core.robot import BODY_HALF_SIZE, RobotSpec, Scale, build_spec

# Travel of the URDF's leg_z joint, which stands for the leg's free vertical motion (URDF has
# no free joint of one axis without limits) [leg lengths]: far above any rise the sim takes.
LEG_Z_TRAVEL = 2000.0  # [l]
# Smallest principal inertia written to the URDF [kg m^2]: a 1 cm leg's own izz (about 1e-22)
# is below what MuJoCo's URDF reader takes (mjMINVAL, 1e-15). Slide joints never use it.
MIN_INERTIA = 1e-14  # [kg m^2]


def mjcf(robot: RobotSpec, config: SimConfig = SimConfig()) -> str:
    """The sim's MuJoCo model of this robot in SI units, at the sim's fine timestep: the
    actuator `push` (ctrl = F pushes), the joints `leg_z` and `stroke` with the stroke's end
    stops, the ground contact and both of the leg's stiffness, E A / l."""
    timestep = JumpSimulation(robot, config).dt * Scale.of(robot).time  # [s]
    spec = build_spec(robot, config.force_scale, timestep, config.damping_ratio, Scale.si())
    # the masses are the design's: MJCF must not fill a body's inertial from its drawn geoms
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    return spec.to_xml()


def example_urdf() -> str:
    """URDF of the paper's example robot (J^ = 0.92, l = 1 m, m^ = 1.9): robot_state_publisher
    will not start without a robot_description, and the sim node sends each run's own."""
    from jump_design_pkg import model
    return urdf(RobotSpec.of_design(model.design_for_jump_rate(0.92, 1.9, 1.0)))


def urdf(robot: RobotSpec, name: str = "two_mass_jumper") -> str:
    """URDF of the robot: links `leg` (the column, m_l) and `body` (m_b), joints `leg_z`
    (world to leg, vertical) and `stroke` (leg to body, 0 to l_acc, effort F), the names
    /joint_states uses. Inertias are those of a solid cylinder (leg) and a cube (body), at
    least MIN_INERTIA."""
    l, d = robot.leg_length, robot.leg_diameter
    half = BODY_HALF_SIZE * l  # the body's box as the sim draws it: 3 x 3 x 2 half sizes [m]
    box = 2.0 * half  # its height [m]
    leg_ixx = max(MIN_INERTIA, robot.leg_mass * (3.0 * (d / 2.0) ** 2 + l ** 2) / 12.0)
    leg_izz = max(MIN_INERTIA, robot.leg_mass * (d / 2.0) ** 2 / 2.0)
    body_i = max(MIN_INERTIA, robot.body_mass * box ** 2 / 6.0)

    def f(x: float) -> str:
        return repr(float(x))

    return f"""<?xml version="1.0"?>
<robot name={quoteattr(name)}>
  <link name="world"/>
  <link name="leg">
    <inertial>
      <origin xyz="0 0 {f(l / 2.0)}"/>
      <mass value="{f(robot.leg_mass)}"/>
      <inertia ixx="{f(leg_ixx)}" iyy="{f(leg_ixx)}" izz="{f(leg_izz)}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 {f(l / 2.0)}"/>
      <geometry><cylinder radius="{f(d / 2.0)}" length="{f(l)}"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 {f(l / 2.0)}"/>
      <geometry><cylinder radius="{f(d / 2.0)}" length="{f(l)}"/></geometry>
    </collision>
  </link>
  <link name="body">
    <inertial>
      <mass value="{f(robot.body_mass)}"/>
      <inertia ixx="{f(body_i)}" iyy="{f(body_i)}" izz="{f(body_i)}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><box size="{f(3.0 * half)} {f(3.0 * half)} {f(box)}"/></geometry>
    </visual>
  </link>
  <joint name="leg_z" type="prismatic">
    <parent link="world"/>
    <child link="leg"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="{f(LEG_Z_TRAVEL * l)}" effort="0" velocity="1e6"/>
  </joint>
  <joint name="stroke" type="prismatic">
    <parent link="leg"/>
    <child link="body"/>
    <origin xyz="0 0 {f(l + box / 2.0)}"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="{f(robot.stroke)}" effort="{f(robot.force)}" velocity="1e6"/>
  </joint>
</robot>
"""
