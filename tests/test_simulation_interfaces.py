"""The ROS simulation standard (simulation_interfaces 2.0) served by a real sim node in its own
process, called as a client written for the standard calls it: the types hash as the
standard's; every call, its results and error codes; a robot commanded on its topic; bad
input answered with the standard's codes while the sim keeps its state."""

import json
import math
import pathlib
import threading

import pytest
from ament_index_python.packages import get_package_share_directory
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.qos import QoSProfile
from diagnostic_msgs.msg import DiagnosticArray
from jump_msgs_defs.msg import SimSettings
from jump_msgs_defs.srv import ComputeDesign
from sensor_msgs.msg import JointState
from simulation_interfaces.action import SimulateSteps
from geometry_msgs.msg import Pose, PoseStamped, Quaternion
from simulation_interfaces.msg import (EntityFilters, Resource, Result, SimulationState,
                                       SimulatorFeatures, TagsFilter)
from simulation_interfaces.srv import (DeleteEntity, GetEntities, GetEntityState,
                                       GetSimulationState, GetSimulatorFeatures,
                                       ResetSimulation, SetSimulationState, SpawnEntity,
                                       StepSimulation)
from std_msgs.msg import Float64MultiArray

from jump_stack_pkg.client import RosClient, poll_until
from jump_stack_pkg.qos import RELIABLE_EVENTS
from jump_stack_pkg.wire import STROKE_COMMANDS_QOS
from jump_sim_pkg.core import export
from jump_sim_pkg.core.robot import RobotSpec
from jump_design_pkg import model

from conftest import DEADLINE, wait_matched, wait_until

# RIHS01 type hashes of simulation_interfaces 2.0.0 as its own release's files give them
# (rosidl_generator_type_description on the tag 2.0.0 of ros-simulation/simulation_interfaces;
# 2.1.0 gives the same for every one of these).
STANDARD_HASHES = {
    "msg/Bounds": "e8624fe51f0f5548197542697d924c5699ac7198f1e4c68e50c3ca2af73f5b3f",
    "msg/EntityCategory": "43bdf7933fddf75f6970f7a8fe7078524355d821d390b3954bb46ac36c03dfe1",
    "msg/EntityFilters": "8e7b12e8ea062f14c55de4877221fe1b7cd9749665a7ad8a4ab855fc4b148303",
    "msg/EntityState": "2e0464a85eb80a939025075d6c20761eca6a4cb9d6baf2c0ba373467c8b598d0",
    "msg/Resource": "2bb1939cf80f8d2f284afba53cbec60b5ff33759bd39b714128ea8867a34c51a",
    "msg/Result": "cf43a306adff3337a0a47143d8f5689933bc70a30478f13b077dc1fe3bc5ad17",
    "msg/SimulationState": "bb9f87ccdd98fba113052a512d9801e84ce732d0a2b3c2b0cb281828de36e415",
    "msg/SimulatorFeatures": "8b101c8529bc0ea3dcf056078254768f39832b9ef0adaf93bd5cea96c0de3305",
    "msg/TagsFilter": "5c3efc51e8ed04c266c09cb4691ec95b964cd410558e01d8c83646b038826b45",
    "srv/DeleteEntity": "ff7e96a5b83dc8e2bb34b8b034480028b3a24d9f8376b2c0590bac3704be3e28",
    "srv/GetEntities": "cb90004c48cd50f37732fb008e22c34c261dd680a723bf0f85d8437ea4498bf7",
    "srv/GetEntityState": "749c91f2a2353d98367b64f2995a0f5842ce92a08ec1ffb3e185540a91557fb5",
    "srv/GetSimulationState": "3362dcebee4b1afebbf9c4beee5c79c1455385aded62092a892d61fde8644f30",
    "srv/GetSimulatorFeatures":
        "abb9439c8cf196722a469fb6c68b44b484f198c2a1356ac38849a29c2a20a794",
    "srv/ResetSimulation": "4ce285d7ff9b8ac70dcc95161f32bf54c05a6f4b13427990e41ab40c36c39646",
    "srv/SetSimulationState": "a868b916dce49974f637ba252141258c4b07b0c06858b88af560e3eb6bfbcb30",
    "srv/SpawnEntity": "66860313e11009faddbfc8568e5d410d1a11607fe75eeb1308671dc0406fe3a7",
    "srv/StepSimulation": "913fe0653690ce6bf8f09f316e6a626747012e9fca31e26719910d417aa8565c",
    "action/SimulateSteps": "f0837c898e1219cd73bf4c041feab41e8c533e8e1057e982744dba7b093467eb",
}
OK, INCORRECT_STATE, NOT_FOUND = Result.RESULT_OK, Result.RESULT_INCORRECT_STATE, \
    Result.RESULT_NOT_FOUND
FAILED, UNSUPPORTED = Result.RESULT_OPERATION_FAILED, Result.RESULT_FEATURE_UNSUPPORTED
SIM_ONLY = ("sim_node",)


def test_every_type_hashes_as_the_standards():
    share = pathlib.Path(get_package_share_directory("simulation_interfaces"))
    for name, expected in STANDARD_HASHES.items():
        description = json.loads((share / f"{name}.json").read_text())
        hashes = {h["type_name"]: h["hash_string"] for h in description["type_hashes"]}
        assert hashes[f"simulation_interfaces/{name}"] == f"RIHS01_{expected}", name


class Sim(RosClient):
    """A client of the standard's services, as any user's node makes them."""

    KINDS = {"get_simulator_features": GetSimulatorFeatures,
             "get_simulation_state": GetSimulationState,
             "set_simulation_state": SetSimulationState, "reset_simulation": ResetSimulation,
             "step_simulation": StepSimulation, "spawn_entity": SpawnEntity,
             "delete_entity": DeleteEntity, "get_entities": GetEntities,
             "get_entity_state": GetEntityState}

    def __init__(self) -> None:
        super().__init__("standard_client")
        self.clients = {name: self.node.create_client(kind, f"/{name}")
                        for name, kind in self.KINDS.items()}

    def call(self, service: str, **fields):
        client = self.clients[service]
        assert poll_until(client.service_is_ready, DEADLINE), service
        future = client.call_async(self.KINDS[service].Request(**fields))
        assert self.wait(future, DEADLINE), service
        return future.result()

    def result(self, service: str, **fields):
        return self.call(service, **fields).result

    def set_state(self, state: int):
        return self.result("set_simulation_state", state=SimulationState(state=state))

    def spawn(self, text: str = "", name: str = "hopper", uri: str = "", **fields):
        return self.call("spawn_entity", name=name, entity_resource=Resource(
            uri=uri, resource_string=text), **fields)

    def state_of(self, entity: str):
        answer = self.call("get_entity_state", entity=entity)
        assert answer.result.result == OK, answer.result.error_message
        return answer.state


@pytest.fixture
def sim(start_stack):
    start_stack(nodes=SIM_ONLY, params={"sim_node": {"real_time_factor": 1.0}})
    client = Sim()
    yield client
    client.close()


@pytest.fixture(scope="module")
def design():
    return model.design_for_jump_rate(0.5, 1.9, 0.4)


def seconds(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def test_a_robot_spawned_stepped_commanded_reset_and_deleted(sim, design):
    features = sim.call("get_simulator_features").features
    assert {SimulatorFeatures.SPAWNING, SimulatorFeatures.STEP_SIMULATION_ACTION,
            SimulatorFeatures.SIMULATION_STATE_PAUSE} <= set(features.features)
    assert list(features.spawn_formats) == ["urdf", "mjcf", "json"]
    assert sim.call("get_simulation_state").state.state == SimulationState.STATE_STOPPED
    answer = sim.spawn(export.urdf(RobotSpec.of_design(design)))
    assert answer.result.result == OK and answer.entity_name == "hopper"
    assert list(sim.call("get_entities").entities) == ["hopper"]
    start = sim.state_of("hopper/body")
    assert start.header.frame_id == "world"
    assert start.pose.position.z == pytest.approx(design.l * (1 + 0.08), rel=1e-2)

    step = sim.result("step_simulation", steps=10)
    assert step.result == INCORRECT_STATE and "PAUSED" in step.error_message
    assert sim.set_state(SimulationState.STATE_PAUSED).result == OK
    again = sim.set_state(SimulationState.STATE_PAUSED)
    assert again.result == SetSimulationState.Response.ALREADY_IN_TARGET_STATE

    states = []  # a default-QoS (reliable) subscriber, as a user's node makes one
    wait_matched(sim.node.create_subscription(JointState, "/joint_states", states.append,
                                              QoSProfile(depth=1000)))
    commands = sim.node.create_publisher(Float64MultiArray, "/stroke_effort_controller/commands",
                                         STROKE_COMMANDS_QOS)
    assert wait_until(lambda: commands.get_subscription_count() > 0)
    commands.publish(Float64MultiArray(data=[design.F]))
    # the command is held from its arrival on: step until the push's effort shows it
    assert wait_until(lambda: sim.result("step_simulation", steps=1).result == OK
                      and states and states[-1].effort[1] == pytest.approx(design.F))
    pushed = sim.state_of("hopper/body")
    assert sim.result("step_simulation", steps=1000).result == OK
    body = sim.state_of("hopper/body")
    dt = (seconds(body.header.stamp) - seconds(pushed.header.stamp)) / 1000
    expected = (design.F - design.m_b * design.constants.g) / design.m_b  # the leg stands
    assert (body.twist.linear.z - pushed.twist.linear.z) / (1000 * dt) == pytest.approx(
        expected, rel=2e-3)
    assert wait_until(lambda: seconds(states[-1].header.stamp) == seconds(body.header.stamp))
    assert list(states[-1].name) == ["leg_z", "stroke"]

    feedback = []
    action = ActionClient(sim.node, SimulateSteps, "/simulate_steps")
    assert action.wait_for_server(DEADLINE)
    goals = 0

    def a_goal_heard_to_its_end() -> bool:
        """A 500-step goal, done; whether its last feedback came. Feedback is volatile: one
        sent before the server's writer has matched a client this new is lost (a loaded
        machine discovers slowly), and a 500-step goal sends its only one at once."""
        nonlocal goals
        feedback.clear()
        goal = action.send_goal_async(SimulateSteps.Goal(steps=500),
                                      feedback_callback=lambda f: feedback.append(f.feedback))
        assert sim.wait(goal, DEADLINE) and goal.result().accepted
        done = goal.result().get_result_async()
        assert sim.wait(done, DEADLINE)
        assert done.result().result.result.result == OK
        goals += 1
        # the last feedback and the result travel apart: the feedback may come after
        return wait_until(lambda: feedback and (feedback[-1].completed_steps,
                                                feedback[-1].remaining_steps) == (500, 0), 5.0)

    assert wait_until(a_goal_heard_to_its_end)
    after = sim.state_of("hopper")
    assert seconds(after.header.stamp) == pytest.approx(
        seconds(body.header.stamp) + goals * 500 * dt, rel=1e-9)

    assert sim.set_state(SimulationState.STATE_PLAYING).result == OK
    assert wait_until(lambda: seconds(sim.state_of("hopper").header.stamp)
                      > seconds(after.header.stamp) + 0.05)
    playing = sim.result("step_simulation", steps=1)
    assert playing.result == INCORRECT_STATE and "PLAYING" in playing.error_message
    # a reset of the clock while playing: it plays on from 0, paced as before
    was = seconds(sim.state_of("hopper").header.stamp)
    assert sim.result("reset_simulation", scope=ResetSimulation.Request.SCOPE_TIME).result == OK
    assert seconds(sim.state_of("hopper").header.stamp) < was
    assert sim.set_state(SimulationState.STATE_PAUSED).result == OK
    # paused when the answer came: a loop still playing would step a period (1 ms of sim
    # time at real time) in the round trips between these reads
    paused = seconds(sim.state_of("hopper").header.stamp)
    assert list(sim.call("get_entities").entities) == ["hopper"]
    assert seconds(sim.state_of("hopper").header.stamp) == paused < 10.0

    long = action.send_goal_async(SimulateSteps.Goal(steps=10**9))
    assert sim.wait(long, DEADLINE) and long.result().accepted
    assert wait_until(lambda: seconds(sim.state_of("hopper").header.stamp) > paused)
    cancel = long.result().cancel_goal_async()
    assert sim.wait(cancel, DEADLINE)
    stopped = long.result().get_result_async()
    assert sim.wait(stopped, DEADLINE)
    assert stopped.result().status == GoalStatus.STATUS_CANCELED
    assert "cancelled after" in stopped.result().result.result.error_message

    assert sim.result("reset_simulation", scope=ResetSimulation.Request.SCOPE_STATE
                      | ResetSimulation.Request.SCOPE_TIME).result == OK
    reset = sim.state_of("hopper/body")
    assert seconds(reset.header.stamp) == 0.0
    assert reset.pose.position.z == start.pose.position.z
    assert sim.set_state(SimulationState.STATE_STOPPED).result == OK
    assert sim.result("delete_entity", entity="nobody").result == NOT_FOUND
    assert sim.result("delete_entity", entity="hopper").result == OK
    assert list(sim.call("get_entities").entities) == []


def test_bad_calls_get_the_standards_codes_and_the_sim_goes_on(sim, design, tmp_path):
    urdf = export.urdf(RobotSpec.of_design(design))
    spawned = SpawnEntity.Response
    for text, fields, code in (
            ("", {}, spawned.NO_RESOURCE), ("hello", {}, spawned.UNSUPPORTED_FORMAT),
            ("<robot", {}, spawned.RESOURCE_PARSE_ERROR),
            (urdf, {"name": "a b"}, spawned.NAME_INVALID),
            (urdf, {"entity_namespace": "1bad"}, spawned.NAMESPACE_INVALID)):
        answer = sim.spawn(text, **fields)
        assert answer.result.result == code, answer.result.error_message
    tilted = sim.spawn(urdf, initial_pose=PoseStamped(
        pose=Pose(orientation=Quaternion(w=0.0, x=1.0))))
    assert tilted.result.result == spawned.INVALID_POSE
    assert "upright" in tilted.result.error_message
    mjcf = tmp_path / "hopper.xml"
    mjcf.write_text(export.mjcf(RobotSpec.of_design(design)))
    from_file = sim.spawn(uri=f"file://{mjcf}", entity_namespace="left")
    assert from_file.result.result == OK, from_file.result.error_message
    assert sim.spawn(urdf).result.result == spawned.NAME_NOT_UNIQUE
    assert sim.spawn(urdf, name="other").result.result == FAILED

    assert sim.result("step_simulation", steps=1).result == INCORRECT_STATE
    assert sim.set_state(SimulationState.STATE_PAUSED).result == OK
    zero = sim.result("step_simulation", steps=0)
    assert zero.result == FAILED and "steps" in zero.error_message
    assert sim.result("step_simulation", steps=10**7).result == FAILED
    assert sim.result("get_entity_state", entity="hopper/arm").result == NOT_FOUND
    assert sim.set_state(SimulationState.STATE_QUITTING).result == UNSUPPORTED
    assert sim.set_state(7).result == SetSimulationState.Response.INCORRECT_TRANSITION
    assert sim.result("reset_simulation", scope=8).result == UNSUPPORTED
    tags = sim.call("get_entities", filters=EntityFilters(tags=TagsFilter(tags=["red"])))
    assert tags.result.result == UNSUPPORTED
    assert sim.call("get_entities", filters=EntityFilters(filter="(")).result.result == FAILED

    # bad commands on the robot's own topic (its namespace): counted, never applied
    diagnostics = []
    sim.node.create_subscription(DiagnosticArray, "/diagnostics", diagnostics.append,
                                 RELIABLE_EVENTS)
    commands = sim.node.create_publisher(Float64MultiArray,
                                         "/left/stroke_effort_controller/commands",
                                         STROKE_COMMANDS_QOS)
    assert wait_until(lambda: commands.get_subscription_count() > 0)
    for data in ([math.nan], [1.0, 2.0]):
        commands.publish(Float64MultiArray(data=data))

    def refused() -> int:
        for array in reversed(list(diagnostics)):
            for status in array.status:
                values = {v.key: v.value for v in status.values}
                if "commands_refused" in values:
                    return int(values["commands_refused"])
        return -1
    assert wait_until(lambda: refused() == 2)
    assert sim.result("step_simulation", steps=100).result == OK
    assert sim.state_of("hopper/body").twist.linear.z == pytest.approx(0.0, abs=1e-3)
    assert sim.call("get_simulation_state").state.state == SimulationState.STATE_PAUSED


def test_the_world_and_the_jumps_keep_out_of_each_others_way(sim, design, stack_client):
    answer = sim.spawn(export.urdf(RobotSpec.of_design(design)))
    assert answer.result.result == OK
    d = ComputeDesign.Response().design
    from jump_design_pkg import convert
    convert.fill_design_msg(d, design, 0, "world_test")
    started = threading.Event()
    run = {}
    thread = threading.Thread(target=lambda: run.setdefault("action", stack_client.simulate(
        d, SimSettings(), timeout_sec=4 * DEADLINE, on_feedback=lambda _: started.set())))
    thread.start()
    assert started.wait(DEADLINE)
    during = sim.result("reset_simulation", scope=ResetSimulation.Request.SCOPE_ALL)
    assert during.result == INCORRECT_STATE and "jump" in during.error_message
    thread.join(4 * DEADLINE)
    assert run["action"] is not None and run["action"].success, stack_client.last_failure

    assert sim.set_state(SimulationState.STATE_PLAYING).result == OK
    refused = stack_client.simulate(d, SimSettings(), timeout_sec=DEADLINE)
    assert refused is not None and not refused.success
    assert "the world is playing" in refused.result.message
    assert sim.set_state(SimulationState.STATE_STOPPED).result == OK
    assert stack_client.simulate(d, SimSettings(), timeout_sec=4 * DEADLINE).success
