"""The exported robot, read back by MuJoCo (its URDF compiler an independent reader): the
design's masses, lengths and joint ranges, and the MJCF jumps as high as the sim measures."""

import math

import mujoco
import pytest

from jump_design_pkg import model
from jump_sim_pkg.core import export
from jump_sim_pkg.core.jump import run_jump
from jump_sim_pkg.core.outcome import Landing, SimConfig
from jump_sim_pkg.core.geometry import MIN_INERTIA
from jump_sim_pkg.core.robot import RobotSpec

DESIGNS = [(0.1, 1.9, 0.92), (0.01, 0.2, 3.0), (2.0, 20.0, 0.05)]  # (l, m^, J^)
FULL = 1e-15  # the MJCF carries every number to the last digit [-]


def robot(l, m_hat, j_hat) -> RobotSpec:
    return RobotSpec.of_design(model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0])


def rise_of_the_mjcf(m: mujoco.MjModel, force: float, length: float) -> float:
    """Push with F from the crouched start, plain mj_step throughout: the rise of the centre of
    mass from where the foot leaves the ground to the apex [m]."""
    data = mujoco.MjData(m)
    data.ctrl[m.actuator("push").id] = force
    mujoco.mj_forward(m, data)
    lift, apex = None, -math.inf
    for _ in range(5_000_000):
        mujoco.mj_step(m, data)
        com = float(data.subtree_com[0][2])
        if lift is None and data.ncon == 0:
            lift = com
        if lift is not None:
            apex = max(apex, com)
            if com < apex - 1e-12 * length:
                return apex - lift
    raise AssertionError("no apex")


@pytest.mark.parametrize("l, m_hat, j_hat", DESIGNS)
def test_the_mjcf_has_the_design_s_figures_in_si_and_jumps_as_the_sim_measures(l, m_hat, j_hat):
    r = robot(l, m_hat, j_hat)
    m = mujoco.MjModel.from_xml_string(export.mjcf(r))
    assert m.opt.gravity[2] == pytest.approx(-r.gravity)
    assert m.body("leg").mass[0] == pytest.approx(r.leg_mass, rel=FULL)
    assert m.body("body").mass[0] == pytest.approx(r.body_mass, rel=FULL)
    assert list(m.jnt_range[m.joint("stroke").id]) == pytest.approx([0.0, r.stroke],
                                                                    rel=FULL)
    assert m.actuator_ctrlrange[m.actuator("push").id][1] == pytest.approx(r.force, rel=2e-4)
    measured = run_jump(r, SimConfig(landing=Landing.NONE)).h_max
    # the sim's own stepping is finer where it matters; plain Euler steps agree to 0.2 %
    assert rise_of_the_mjcf(m, r.force, l) == pytest.approx(measured, rel=5e-3)


@pytest.mark.parametrize("l, m_hat, j_hat", DESIGNS)
def test_the_urdf_read_by_mujoco_has_the_design_s_masses_joints_and_ranges(l, m_hat, j_hat):
    r = robot(l, m_hat, j_hat)
    m = mujoco.MjModel.from_xml_string(export.urdf(r))
    assert m.body("leg").mass[0] == pytest.approx(r.leg_mass, rel=1e-12)
    assert m.body("body").mass[0] == pytest.approx(r.body_mass, rel=1e-12)
    assert [m.joint(i).name for i in range(m.njnt)] == ["leg_z", "stroke"]  # /joint_states
    assert all(m.jnt_type[i] == mujoco.mjtJoint.mjJNT_SLIDE for i in range(m.njnt))
    assert list(m.jnt_range[m.joint("stroke").id]) == pytest.approx([0.0, r.stroke], rel=1e-12)
    # the body sits on top of the leg's column
    mujoco.mj_forward(m, data := mujoco.MjData(m))
    assert data.xpos[m.body("body").id][2] > l


@pytest.mark.parametrize("l, m_hat, j_hat", DESIGNS)
def test_the_mjcf_and_the_urdf_are_the_same_rigid_bodies(l, m_hat, j_hat):
    # masses, centres of mass and principal inertias (the leg a cylinder, the body its box),
    # each file read by MuJoCo's own compiler; it may order a body's principal axes its way
    r = robot(l, m_hat, j_hat)
    models = [mujoco.MjModel.from_xml_string(text) for text in (export.mjcf(r), export.urdf(r))]
    datas = [mujoco.MjData(m) for m in models]
    for m, data in zip(models, datas):
        mujoco.mj_forward(m, data)
    (mj, ur), (dj, du) = models, datas
    assert sum(mj.body_mass) == sum(ur.body_mass) == pytest.approx(r.body_mass + r.leg_mass,
                                                                   rel=FULL)
    for part in ("leg", "body"):
        assert mj.body(part).mass[0] == ur.body(part).mass[0]
        assert list(dj.xipos[mj.body(part).id]) == pytest.approx(
            list(du.xipos[ur.body(part).id]), rel=1e-12, abs=1e-15)
        assert sorted(mj.body(part).inertia) == pytest.approx(sorted(ur.body(part).inertia),
                                                              rel=1e-12)
    # the leg's inertias are the cylinder's: about its axis m r^2 / 2 (a placeholder was
    # 1.3e4x off there once), across m (3 r^2 + l^2) / 12
    radius = 0.5 * r.leg_diameter
    assert min(mj.body("leg").inertia) == pytest.approx(
        max(MIN_INERTIA, r.leg_mass * radius ** 2 / 2.0), rel=1e-12)
    assert max(mj.body("leg").inertia) == pytest.approx(
        r.leg_mass * (3.0 * radius ** 2 + l ** 2) / 12.0, rel=1e-12)
    assert ur.body_geomnum[ur.body("body").id] == 1  # the body collides, as its box


def test_the_urdf_names_the_stroke_for_ros2_control():
    from xml.etree import ElementTree
    r = robot(0.1, 1.9, 0.92)
    (control,) = ElementTree.fromstring(export.urdf(r)).findall("ros2_control")
    assert control.find("hardware/plugin").text == export.ROS2_CONTROL_PLUGIN
    (joint,) = control.findall("joint")
    assert joint.get("name") == "stroke"
    (command,) = joint.findall("command_interface")
    assert command.get("name") == "effort"
    assert [float(p.text) for p in command.findall("param")] == [-r.force, r.force]
    assert [s.get("name") for s in joint.findall("state_interface")] == [
        "position", "velocity", "effort"]


def test_the_robot_robot_state_publisher_starts_with_is_the_paper_s_example():
    # the launch file's until the first run sends its own: a URDF with /joint_states' joints
    m = mujoco.MjModel.from_xml_string(export.example_urdf())
    example = robot(1.0, 1.9, 0.92)
    assert [m.joint(i).name for i in range(m.njnt)] == ["leg_z", "stroke"]
    assert m.body("body").mass[0] == pytest.approx(example.body_mass, rel=1e-12)
    assert list(m.jnt_range[m.joint("stroke").id]) == pytest.approx([0.0, example.stroke],
                                                                    rel=1e-12)


def test_a_motor_driven_robot_s_mjcf_has_its_motor_and_jumps_as_the_sim_measures():
    from jump_design_pkg.catalog import catalog
    from jump_design_pkg.drive import drive_of
    design = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9)[0]
    motor = catalog()["faulhaber_1331_t_012_sr"].motor
    drive = drive_of(design, motor, 0.0)
    r = RobotSpec.of_design(design).driven_by(motor, drive.ratio)
    m = mujoco.MjModel.from_xml_string(export.mjcf(r))
    push = m.actuator("push").id
    assert m.actuator_gainprm[push][0] == pytest.approx(drive.stall_force, rel=FULL)
    assert -m.actuator_biasprm[push][2] == pytest.approx(
        float(motor.speed_slope(drive.ratio)), rel=FULL)
    assert m.dof_armature[m.joint("stroke").dofadr[0]] == pytest.approx(
        float(motor.reflected_inertia(drive.ratio)), rel=FULL)
    measured = run_jump(r, SimConfig(landing=Landing.NONE)).h_max
    assert measured == pytest.approx(drive.jump.h_max, rel=5e-4)
    assert rise_of_the_mjcf(m, 1.0, 0.1) == pytest.approx(measured, rel=5e-3)  # full voltage
