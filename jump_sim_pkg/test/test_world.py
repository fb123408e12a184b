"""The world of the simulation interfaces (core/world.py, core/spawn.py), without ROS: a robot
spawned from its URDF, its MJCF or its design's JSON is one and the same MuJoCo robot; it
pushes as Newton says under a held command; resets, names and refusals."""

import json
import math

import numpy as np
import pytest

from jump_design_pkg import model
from jump_sim_pkg.core import export
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.core.spawn import SpawnRefused
from jump_sim_pkg.core.world import (SCOPE_SPAWNED, SCOPE_STATE, SCOPE_TIME, World,
                                     WorldError)

UPRIGHT = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), "")


@pytest.fixture(scope="module")
def design():
    return model.design_for_jump_rate(0.5, 1.9, 0.4)


def design_json(design) -> str:
    report = {"design_id": "abc", "l": design.l, "l_acc": design.l_acc, "d": design.d,
              "m_b": design.m_b, "m_l": design.m_l, "F": design.F, "k_leg": design.k_leg,
              "g": design.constants.g, "k_foot": 0.0, "zeta_foot": 1.0}
    return json.dumps(report)


def spawned(text: str, uri: str = "", name: str = "hopper"):
    world = World(export.si_model)
    entity = world.spawn(name, False, uri, text, "", *UPRIGHT)
    return world, entity


def test_urdf_mjcf_and_json_spawn_the_same_robot(design, tmp_path):
    robot = RobotSpec.of_design(design)
    path = tmp_path / "hopper.xml"
    path.write_text(export.mjcf(robot))
    worlds = [spawned(export.urdf(robot)), spawned("", uri=f"file://{path}"),
              spawned(design_json(design))]
    kinds = [entity.kind for _, entity in worlds]
    assert kinds == ["urdf", "mjcf", "json"]
    for world, entity in worlds:
        entity.offer(design.F)
        world.advance(3000)
    states = [np.concatenate(entity.joints()) for _, entity in worlds]
    for state in states[1:]:
        np.testing.assert_allclose(state, states[0], rtol=1e-9, atol=1e-12)
    masses = [entity.model.body_mass for _, entity in worlds]
    np.testing.assert_array_equal(masses[1], masses[0])


def test_a_held_command_pushes_the_body_as_newton_says(design):
    world, entity = spawned(export.urdf(RobotSpec.of_design(design)))
    world.advance(2000)  # settled on the ground contact
    v0 = entity.link_state("body").linear[2]
    entity.offer(design.F)
    steps = 1000
    world.advance(steps)
    t = steps * entity.timestep
    body = entity.link_state("body")
    # the leg stands on the ground (stiff contact): the body alone accelerates; within 2e-3,
    # what the stop and the contact let go of as the body leaves its lower stop (-1.0e-3)
    expected = (design.F - design.m_b * design.constants.g) / design.m_b
    assert (body.linear[2] - v0) / t == pytest.approx(expected, rel=2e-3)
    assert body.linear_acceleration[2] == pytest.approx(expected, rel=1e-3)
    assert entity.joints()[2][1] == pytest.approx(design.F, rel=1e-12)  # the push's effort
    assert world.time == pytest.approx(3000 * entity.timestep, rel=1e-12)


def test_a_command_beyond_the_actuator_is_clipped_to_f(design):
    world, entity = spawned(export.urdf(RobotSpec.of_design(design)))
    entity.offer(-5.0 * design.F)
    world.advance(10)
    assert entity.joints()[2][1] == pytest.approx(-design.F, rel=1e-12)
    assert (entity.commands, entity.clipped) == (1, 1)


def test_resets_by_scope(design):
    world, entity = spawned(export.urdf(RobotSpec.of_design(design)))
    start = entity.link_state("body").position
    entity.offer(design.F)
    world.advance(2000)
    assert entity.link_state("body").position[2] > start[2] + 1e-3
    world.reset(SCOPE_STATE)
    assert entity.link_state("body").position == start
    assert world.time > 0.0 and entity.command == 0.0
    world.reset(SCOPE_TIME)
    assert world.time == 0.0 and world.entity is entity
    world.reset(SCOPE_SPAWNED)
    assert world.entity is None
    with pytest.raises(WorldError, match="scope: 8") as refused:
        world.reset(8)
    assert refused.value.code == "FEATURE_UNSUPPORTED"


def test_names_links_and_one_robot_at_a_time(design):
    world, entity = spawned(export.urdf(RobotSpec.of_design(design)))
    assert world.names("") == ["hopper"] and world.names("^hop") == ["hopper"]
    assert world.names("x") == []
    assert world.find("hopper/body") == (entity, "body")
    assert world.find("hopper") == (entity, "leg")
    for name in ("nobody", "hopper/arm"):
        with pytest.raises(WorldError, match="no ") as refused:
            world.find(name)
        assert refused.value.code == "NOT_FOUND"
    with pytest.raises(WorldError) as refused:
        world.names("(")
    assert refused.value.code == "OPERATION_FAILED" and "filters.filter" in str(refused.value)
    text = export.urdf(RobotSpec.of_design(design))
    for name, renaming, code in (("hopper", False, "NAME_NOT_UNIQUE"),
                                 ("other", False, "OPERATION_FAILED"),
                                 ("a b", False, "NAME_INVALID"), ("", False, "NAME_INVALID")):
        with pytest.raises(SpawnRefused) as refused:
            world.spawn(name, renaming, "", text, "", *UPRIGHT)
        assert refused.value.code == code, (name, str(refused.value))
    world.delete("hopper")
    assert world.spawn("", True, "", text, "", *UPRIGHT).name == "two_mass_jumper"


@pytest.mark.parametrize("uri, text, code, words", [
    ("", "", "NO_RESOURCE", "both uri and resource_string"),
    ("", "hello", "UNSUPPORTED_FORMAT", "neither JSON nor XML"),
    ("", "<robot", "RESOURCE_PARSE_ERROR", "not well-formed"),
    ("", "<sdf/>", "UNSUPPORTED_FORMAT", "<sdf>"),
    ("", '<robot name="r"/>', "RESOURCE_PARSE_ERROR", "jump_physics"),
    ("", '<mujoco><worldbody/></mujoco>', "RESOURCE_PARSE_ERROR", "no 'leg_z'"),
    ("", '{"l": 1}', "RESOURCE_PARSE_ERROR", "no 'l_acc'"),
    ("", '[1]', "RESOURCE_PARSE_ERROR", "one JSON object"),
    ("/no/such/robot.urdf", "", "NOT_FOUND", "cannot read"),
    ("package://x/robot.urdf", "", "UNSUPPORTED_FORMAT", "package://"),
])
def test_a_bad_resource_is_refused_with_the_standards_code(uri, text, code, words):
    with pytest.raises(SpawnRefused) as refused:
        World(export.si_model).spawn("r", False, uri, text, "", *UPRIGHT)
    assert refused.value.code == code and words in str(refused.value)


def test_a_design_whose_numbers_are_bad_is_refused_naming_the_field(design):
    report = json.loads(design_json(design))
    report["k_leg"] = -1.0
    with pytest.raises(SpawnRefused, match="axial_stiffness") as refused:
        World(export.si_model).spawn("r", False, "", json.dumps(report), "", *UPRIGHT)
    assert refused.value.code == "RESOURCE_PARSE_ERROR"


@pytest.mark.parametrize("position, orientation, frame, words", [
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), "", "upright"),
    ((0.0, 0.0, -0.1), (1.0, 0.0, 0.0, 0.0), "", "below the ground"),
    ((math.nan, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), "", "not finite"),
    ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), "map", "'map'"),
])
def test_a_pose_the_robot_cannot_stand_in_is_refused(design, position, orientation, frame,
                                                     words):
    with pytest.raises(SpawnRefused) as refused:
        World(export.si_model).spawn("r", False, "", export.urdf(RobotSpec.of_design(design)),
                                     "", position, orientation, frame)
    assert refused.value.code == "INVALID_POSE" and words in str(refused.value)


def test_a_spawn_pose_places_the_robot_and_drops_it(design):
    world = World(export.si_model)
    entity = world.spawn("r", False, "", export.urdf(RobotSpec.of_design(design)), "",
                         (1.0, -2.0, 0.05), (1.0, 0.0, 0.0, 0.0), "world")
    leg = entity.link_state("leg")
    assert leg.position == pytest.approx((1.0, -2.0, 0.05), abs=1e-12)
    fall = math.sqrt(2.0 * 0.04 / design.constants.g)  # [s] to fall 4 cm, still in the air
    world.advance(int(fall / entity.timestep))
    assert entity.link_state("leg").linear[2] == pytest.approx(-design.constants.g * fall,
                                                               rel=1e-3)


def test_a_diverging_step_leaves_the_state_where_it_was(design):
    world, entity = spawned(export.urdf(RobotSpec.of_design(design)))
    world.advance(100)
    before = entity.joints()[:2]  # positions and speeds (the forces follow the new gravity)
    entity.model.opt.gravity[2] = -1e15  # [m/s^2]: speeds beyond what MuJoCo takes (1e10)
    with pytest.raises(WorldError, match="diverged") as refused:
        world.advance(1000)
    assert refused.value.code == "OPERATION_FAILED"
    assert entity.joints()[:2] == before
