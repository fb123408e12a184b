"""Outside control through real nodes in real processes: the reference controller in lockstep
against the sim's own jump, twice the same; /joint_states once a control period; a controller
in this process whose bad commands are counted and never applied; no controller, and one
killed mid-run; refused settings."""

import signal
import threading

import pytest
from rclpy.qos import QoSProfile
from diagnostic_msgs.msg import DiagnosticArray
from jump_msgs_defs.msg import JumpResult, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from jump_stack_pkg.qos import RELIABLE_EVENTS
from jump_stack_pkg.wire import STROKE_COMMANDS_QOS, STROKE_COMMANDS_TOPIC
from jump_sim_pkg.core import export
from jump_sim_pkg.core.control import CommandSlot
from jump_sim_pkg.core.jump import Control, SimConfig, run_jump
from jump_sim_pkg.core.verdict import OUTSIDE_CONTROL
from jump_sim_pkg.ros import reference_controller as ref
from jump_sim_pkg.ros.convert import robot_from_design

from conftest import DEADLINE, run_jumpctl, wait_matched, wait_until

READY = DEADLINE
EXTERNAL = SimSettings(control=SimSettings.CONTROL_EXTERNAL, controller="reference_controller")
WITH_CONTROLLER = ("design_node", "sim_node", "monitor_node", "reference_controller")


def design(client):
    response = client.design(ComputeDesign.Request(leg_length=0.4, jump_rate=1.0,
                                                   mass_rate=10.0))
    assert response.success, response.message
    return response.design


def test_the_reference_controller_in_lockstep_jumps_as_the_sim_does_and_twice_the_same(
        start_stack, stack_client):
    start_stack(nodes=WITH_CONTROLLER)
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    joint_states = []
    # reliable, as a user's node subscribes by default, with room for every message of a run
    wait_matched(stack_client.node.create_subscription(JointState, "/joint_states",
                                                       joint_states.append,
                                                       QoSProfile(depth=10_000)))
    runs, canned = [], None
    for _ in range(2):
        if runs:  # the sim's own jump between them: its /joint_states are no run's of the
            # controller, which answers them (its reflex done) and must not mix them in
            canned = stack_client.simulate(d, SimSettings(), timeout_sec=DEADLINE)
            assert canned is not None and canned.success, stack_client.last_failure
        action = stack_client.simulate(d, EXTERNAL, include_trajectory=True,
                                       timeout_sec=4 * DEADLINE)
        assert action is not None and action.success, (stack_client.last_failure,
                                                        action and action.message)
        runs.append(action)
        result = action.result
        end = result.header.stamp.sec + 1e-9 * result.header.stamp.nanosec  # sim clock [s]

        def of_this_run() -> int:
            return sum(1 for m in list(joint_states) if end - result.sim_time - 1e-9
                       <= m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec <= end + 1e-9)
        # /joint_states at the start of every control period, and nothing else
        assert wait_until(lambda: of_this_run() >= result.commands)
        assert of_this_run() == result.commands > 500
    first, second = (run.result for run in runs)
    assert first.h_max == pytest.approx(canned.result.h_max, rel=1e-3)
    assert first.message.startswith("outside control: ")
    assert first.settings.control == SimSettings.CONTROL_EXTERNAL
    assert first.settings.lockstep == SimSettings.LOCKSTEP_ON
    assert first.settings.control_rate == 1000.0
    # deterministic: the same trajectory to the last bit, the same figures
    for field in ("time", "stroke", "body_velocity", "leg_force", "actuator_force"):
        assert list(getattr(runs[0].trajectory, field)) == list(getattr(runs[1].trajectory,
                                                                        field)), field
    assert (first.h_max, first.steps, first.commands) == (second.h_max, second.steps,
                                                          second.commands)
    # the monitor's last verdict on the design is the last run's: judged on its loads alone
    assert wait_until(lambda: OUTSIDE_CONTROL in getattr(
        stack_client.verdict(d.design_id, timeout_sec=1.0), "reason", ""))


def test_bad_commands_are_counted_never_applied_and_the_run_is_the_cores(start_stack,
                                                                          stack_client):
    """A controller in this process answers each state with a NaN, two values and then its
    command: the run is the core's run of the same law, to the last bit."""
    start_stack(nodes=("design_node", "sim_node", "monitor_node"))
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    robot = robot_from_design(d)
    reflex = ref.JumpReflex(ref.Robot(export.urdf(robot)), 1e-3)
    node = stack_client.node
    commands = node.create_publisher(Float64MultiArray, STROKE_COMMANDS_TOPIC,
                                     STROKE_COMMANDS_QOS)

    def answer(state: JointState) -> None:
        commands.publish(Float64MultiArray(data=[float("nan")]))
        commands.publish(Float64MultiArray(data=[1.0, 2.0]))
        commands.publish(Float64MultiArray(data=[reflex.command(
            state.position[1], state.velocity[1], state.effort[0])]))

    node.create_subscription(JointState, "/joint_states", answer, 10)
    statuses = []
    wait_matched(node.create_subscription(DiagnosticArray, "/diagnostics", lambda a: statuses.extend(
        s for s in a.status if s.name == "sim_node: simulation"), RELIABLE_EVENTS))
    action = stack_client.simulate(d, SimSettings(control=SimSettings.CONTROL_EXTERNAL),
                                   timeout_sec=4 * DEADLINE)
    assert action is not None and action.success, stack_client.last_failure
    result = action.result
    # the core, with the same law answering each state in its own process
    slot, core_reflex = CommandSlot(), ref.JumpReflex(ref.Robot(export.urdf(robot)), 1e-3)

    def on_control(sample):
        slot.offer([core_reflex.command(sample.stroke, sample.stroke_velocity,
                                        sample.ground_force)])
    core = run_jump(robot, SimConfig(control=Control.EXTERNAL), commands=slot,
                    on_control=on_control)
    assert (result.h_max, result.steps, result.commands) == (core.h_max, core.steps,
                                                             core.commands)

    def refused() -> int:
        values = {v.key: v.value for v in statuses[-1].values} if statuses else {}
        return int(values.get("commands_refused", -1))
    assert wait_until(lambda: refused() == 2 * result.commands), refused()
    assert "commands refused, the last: 2 values where one is expected" in statuses[-1].message


def test_no_controller_ends_the_run_at_once_naming_what_is_missing(start_stack, stack_client):
    start_stack(nodes=("design_node", "sim_node", "monitor_node"),
                params={"sim_node": {"command_timeout": 1.0}})
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    for settings, says in (
            (SimSettings(control=SimSettings.CONTROL_EXTERNAL),
             "no controller: nothing publishes on /stroke_effort_controller/commands and "
             "subscribes to /joint_states within 1 s"),
            (EXTERNAL, "the controller 'reference_controller' not on "
                       "/stroke_effort_controller/commands and /joint_states within 1 s")):
        action = stack_client.simulate(d, settings, timeout_sec=DEADLINE)
        assert action is not None and not action.success
        assert action.result.status == JumpResult.STATUS_TIMEOUT
        assert says in action.result.message


def test_a_controller_killed_mid_run_ends_it_with_the_sim_time_it_stopped_at(start_stack,
                                                                              stack_client):
    stack = start_stack(nodes=WITH_CONTROLLER, params={"sim_node": {"command_timeout": 2.0}})
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    heard = threading.Event()
    stack_client.node.create_subscription(JointState, "/joint_states",
                                          lambda _: heard.set(), 10)
    done = []
    worker = threading.Thread(target=lambda: done.append(
        stack_client.simulate(d, EXTERNAL, timeout_sec=4 * DEADLINE)))
    worker.start()
    assert heard.wait(DEADLINE)
    stack.processes["reference_controller"].send_signal(signal.SIGKILL)
    worker.join(4 * DEADLINE)
    assert done and done[0] is not None, stack_client.last_failure
    result = done[0].result
    assert result.status == JumpResult.STATUS_TIMEOUT, result.message
    assert "outside control ended the run during" in result.message
    assert "no command answered the state at" in result.message


def test_the_sim_hands_the_controller_its_rate_and_the_force_it_simulates(start_stack,
                                                                         stack_client):
    """A run at 200 Hz and 0.9 F: the reference controller brakes for 200 Hz (its own default
    is 1000 Hz; at 0.9 F a gain for 1000 Hz held 5 ms would ring the brake out) and pushes
    with 0.9 F, as the sim's own run does."""
    start_stack(nodes=WITH_CONTROLLER)
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    canned = stack_client.simulate(d, SimSettings(force_scale=0.9), timeout_sec=DEADLINE)
    assert canned is not None and canned.success, stack_client.last_failure
    settings = SimSettings(control=SimSettings.CONTROL_EXTERNAL, control_rate=200.0,
                           force_scale=0.9, controller="reference_controller")
    action = stack_client.simulate(d, settings, timeout_sec=4 * DEADLINE)
    assert action is not None and action.success, (stack_client.last_failure, action.message)
    result = action.result
    assert result.h_max == pytest.approx(canned.result.h_max, rel=1e-3)
    assert result.commands_clipped == 0  # it asked for 0.9 F, not F
    assert result.t_settled > result.t_touchdown > 0.0  # braked to rest at 200 Hz
    assert result.settings.control_rate == 200.0


@pytest.mark.parametrize("settings, says", [
    (SimSettings(control=9), "settings.control: unknown value 9"),
    (SimSettings(control=SimSettings.CONTROL_EXTERNAL, lockstep=7),
     "settings.lockstep: unknown value 7"),
    (SimSettings(control=SimSettings.CONTROL_EXTERNAL, controller="no such node!"),
     "settings.controller: not a node name ROS takes"),
    (SimSettings(control=SimSettings.CONTROL_EXTERNAL, landing_mode=SimSettings.LANDING_LOCKED),
     "landing: locked is the sim's own landing"),
    (SimSettings(control=SimSettings.CONTROL_EXTERNAL, control_rate=-5.0),
     "control_rate: must be > 0"),
])
def test_settings_outside_control_cannot_use_are_refused_by_name(start_stack, stack_client,
                                                                 settings, says):
    start_stack(nodes=("design_node", "sim_node", "monitor_node"))
    assert stack_client.stack_ready(READY)
    action = stack_client.simulate(design(stack_client), settings, timeout_sec=DEADLINE)
    assert action is not None and action.result.status == JumpResult.STATUS_REJECTED
    assert says in action.result.message


def test_jumpctl_jumps_under_outside_control(start_stack):
    start_stack(nodes=WITH_CONTROLLER)
    done = run_jumpctl("jump", "--leg-length", "0.4", "--jump-rate", "1", "--mass-rate", "10",
                       "--control", "external", "--controller", "reference_controller",
                       "--json", timeout=4 * DEADLINE)
    assert done.returncode == 0, done.stderr
    import json
    report = json.loads(done.stdout)
    assert report["sim"]["settings"]["control"] == "external"
    assert report["sim"]["commands"] > 500
    assert OUTSIDE_CONTROL in report["verdict"]["reason"]
    refused = run_jumpctl("jump", "--leg-length", "0.4", "--jump-rate", "1", "--control",
                          "outside")
    assert refused.returncode == 2 and "--control" in refused.stderr
    refused = run_jumpctl("jump", "--leg-length", "0.4", "--jump-rate", "1", "--control",
                          "external", "--render", "jump.png")
    assert refused.returncode == 2 and "--render: films the jump again" in refused.stderr
