"""The whole stack end to end: real design, sim and monitor nodes, each in its own process."""

import contextlib
import csv
import json
import os
import sys
import threading
import time

import pytest

from action_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from jump_design_pkg import model
from jump_stack_pkg.qos import (KEPT_RESULTS, KEPT_TRAJECTORIES, PHASE_EVENTS, RELIABLE_EVENTS,
                                 SENSOR_STATE)
from jump_msgs_defs.action import SimulateJump
from jump_msgs_defs.msg import JumpResult, JumpState, JumpTrajectory, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from rcl_interfaces.srv import GetParameters
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from mcap_ros2.reader import read_ros2_messages

from jump_sim_pkg.ros import convert

from conftest import DEADLINE, run_jumpctl, wait_matched, wait_until

READY = 60.0  # [s] for three fresh node processes to be discovered, on a loaded machine


def design(client, l=0.1, j_hat=0.92, m_hat=1.9):
    response = client.design(ComputeDesign.Request(jump_rate=j_hat, leg_length=l,
                                                   mass_rate=m_hat))
    assert response.success, response.message
    return response.design


def assert_on_grid(times: list[float], period: float) -> None:
    """A best-effort stream at `period` of sim time: never backwards, and on its grid. A
    Python subscriber of streams from a run 30x faster than real time misses some messages
    (the mean /clock spacing once read 12 ms), so: every gap is a whole number of periods,
    within a step (a message goes with the first state sample on or after its grid time, and
    a sample with the first step that reaches it: up to one 1 ms flight step late), and the
    shortest is one period."""
    assert len(times) > 10 and all(b > a for a, b in zip(times, times[1:]))
    gaps = [b - a for a, b in zip(times, times[1:])]
    periods = [round(gap / period) for gap in gaps]
    off = [(gap, n) for gap, n in zip(gaps, periods) if n < 1 or abs(gap - period * n) > 1.1e-3]
    assert not off, off
    assert min(periods) == 1, gaps


def test_jump_passes_and_streams_state(start_stack, stack_client):
    start_stack()
    assert stack_client.stack_ready(READY)
    states, joints, diagnostics, clocks, trajectories = [], [], [], [], []
    node = stack_client.node
    wait_matched(
        node.create_subscription(JumpState, "/jump/state", states.append, SENSOR_STATE),
        node.create_subscription(JumpTrajectory, "/jump/trajectory", trajectories.append,
                                 KEPT_TRAJECTORIES),
        node.create_subscription(Clock, "/clock", clocks.append, SENSOR_STATE),
        node.create_subscription(JointState, "/joint_states", joints.append, SENSOR_STATE),
        node.create_subscription(DiagnosticArray, "/diagnostics", diagnostics.append,
                                 RELIABLE_EVENTS))
    d = design(stack_client)
    result = stack_client.simulate(d, SimSettings(), include_trajectory=True)
    assert result.success, result.message
    r = result.result
    assert r.design_id == d.design_id and r.mujoco_version
    assert abs(r.h_max / d.predicted_h_max - 1.0) < 0.005
    verdict = stack_client.verdict(d.design_id)
    assert verdict is not None and verdict.passed and not verdict.missing, verdict
    assert abs(verdict.h_max_rel_error) < 0.005
    assert verdict.predicted_h_max == d.predicted_h_max
    ours = [s for s in states if s.design_id == d.design_id]
    assert len(ours) > 10
    stamps = [s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in ours]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    assert max(s.com_height for s in ours) > ours[0].com_height + 0.5 * d.predicted_h_max
    assert joints and list(joints[-1].name) == ["leg_z", "stroke"]
    # the live stream at the default 100 Hz of sim time
    assert_on_grid(stamps, 0.01)
    # the run's trajectory: every sample, 1 ms of sim time apart, from the start to the end;
    # the same in the action's result and on the topic, stamped at the run's end
    (trajectory,) = [t for t in trajectories if t.design_id == d.design_id]
    assert trajectory == result.trajectory
    assert trajectory.header.stamp == r.header.stamp and trajectory.sample_period == 1e-3
    times = list(trajectory.time)
    # the run's first state (crouched, at 0), the samples on their grid (the first within a
    # millisecond: after steps), the landing's peak load, and its last state (settled)
    assert times[0] == 0.0 < times[1] < 1e-3 and times[-1] == pytest.approx(r.sim_time, abs=1e-12)
    assert trajectory.phase[0] == JumpState.PHASE_CROUCHED
    assert trajectory.phase[-1] == JumpState.PHASE_SETTLED
    assert all(abs(b - a - 1e-3) < 1.01e-3 and b > a for a, b in zip(times, times[1:]))
    assert len(times) >= 0.999 * r.sim_time / 1e-3
    start = trajectory.start.sec + 1e-9 * trajectory.start.nanosec
    assert abs(start + r.sim_time - (r.header.stamp.sec + 1e-9 * r.header.stamp.nanosec)) < 1e-9
    # each live sample is one of the trajectory's, value for value
    row = {round(start + t, 9): k for k, t in enumerate(times)}
    for state in ours:
        k = row[round(stamps[ours.index(state)], 9)]
        # (a last state on the live grid went out in the phase it ended; the row names the
        # phase it is: settled)
        assert state.phase == trajectory.phase[k] or k == len(times) - 1
        for field in ("body_height", "leg_height", "com_velocity", "ground_force"):
            assert getattr(state, field) == getattr(trajectory, field)[k], field
    # both streams come from the same samples
    by_stamp = {(s.header.stamp.sec, s.header.stamp.nanosec): s for s in ours}
    paired = [(j, by_stamp[(j.header.stamp.sec, j.header.stamp.nanosec)]) for j in joints
              if (j.header.stamp.sec, j.header.stamp.nanosec) in by_stamp]
    assert len(paired) > 10
    for joint, state in paired:
        assert list(joint.position) == [state.leg_height, state.stroke]
        assert list(joint.effort) == [state.ground_force, state.actuator_force]
        assert joint.velocity[0] == state.leg_velocity
        assert abs(state.com_height) < 10.0 and state.phase <= JumpState.PHASE_SETTLED
    # /clock: sim time, never backwards, on the default 100 Hz grid
    ticks = [c.clock.sec + 1e-9 * c.clock.nanosec for c in clocks]
    assert_on_grid([t for t in ticks if stamps[0] <= t <= stamps[-1]], 0.01)
    def ours():
        return [s for array in diagnostics for s in array.status if s.hardware_id == d.design_id]

    assert wait_until(ours)
    # the leg passes the jump but not the landing: WARN, with the figures; said once
    assert [s.level for s in ours()] == [DiagnosticStatus.WARN]
    assert any(kv.key == "h_max_rel_error" for kv in ours()[0].values)
    # and the monitor's summary, every second, jump or no jump, at the last verdict's level
    def summaries():
        return [(s, array.header.stamp.sec + 1e-9 * array.header.stamp.nanosec)
                for array in list(diagnostics) for s in array.status
                if s.name == "monitor_node: summary"]

    def after():
        return [(s, t) for s, t in summaries() if f"last: design {d.design_id}" in s.message]

    assert wait_until(lambda: len(after()) >= 2), [s.message for s, _ in summaries()]
    summaries, after = summaries(), after()
    assert len(after) >= 2, [s.message for s, _ in summaries]
    assert all(s.level == DiagnosticStatus.WARN for s, _ in after)
    assert {kv.key: kv.value for kv in after[-1][0].values}["judged"] == "1"
    gaps = [b - a for (_, a), (_, b) in zip(summaries, summaries[1:])]
    assert all(0.5 < gap < 1.5 for gap in gaps), gaps


def test_a_feedback_callback_that_raises_costs_the_goal_nothing(start_stack, stack_client):
    # the callback runs on the client's executor thread, which an exception would stop: the
    # result would then never be taken, and simulate() would wait out its timeout
    start_stack()
    assert stack_client.stack_ready(READY)
    heard = []

    def broken(state) -> None:
        heard.append(state.phase)
        raise RuntimeError("a bug of the caller's")

    done = stack_client.simulate(design(stack_client), SimSettings(), timeout_sec=30.0,
                                 on_feedback=broken)
    assert done is not None and done.success, stack_client.last_failure
    assert heard == [JumpState.PHASE_CROUCHED]  # its first feedback, then no more
    # and the client serves on: the next goal has its feedback
    phases = []
    assert stack_client.simulate(design(stack_client), SimSettings(), timeout_sec=30.0,
                                 on_feedback=lambda state: phases.append(state.phase)).success
    assert phases[:3] == [JumpState.PHASE_CROUCHED, JumpState.PHASE_STROKE,
                          JumpState.PHASE_FLIGHT], phases


def test_joint_states_at_a_rate_of_their_own(start_stack, stack_client):
    start_stack(params={"sim_node": {"publish_rate": 1000.0, "joint_state_rate": 50.0}})
    assert stack_client.stack_ready(READY)
    states, joints, by_default, best_effort = [], [], [], []
    node = stack_client.node
    # reliable, as ROS's joint state publishers are: a subscriber with default QoS (depth 10)
    # and a best-effort one both receive it; a deep reliable one keeps every message of an
    # unpaced run, whatever the load on the machine
    wait_matched(node.create_subscription(JumpState, "/jump/state", states.append,
                                          SENSOR_STATE),
                 node.create_subscription(JointState, "/joint_states", joints.append,
                                          QoSProfile(depth=1000)),
                 node.create_subscription(JointState, "/joint_states", by_default.append, 10),
                 node.create_subscription(JointState, "/joint_states", best_effort.append,
                                          SENSOR_STATE))
    result = stack_client.simulate(design(stack_client), SimSettings())
    assert result.success, result.message
    stamp = lambda msg: msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec  # noqa: E731
    assert_on_grid([stamp(j) for j in joints], 0.02)
    assert wait_until(lambda: by_default and best_effort), (len(by_default), len(best_effort))
    # the state stream keeps publish_rate, 1 kHz: its shortest gap is 1 ms
    ours = [stamp(s) for s in states if s.design_id == result.result.design_id]
    assert min(b - a for a, b in zip(ours, ours[1:])) < 1.5e-3


def test_a_python_subscriber_gets_every_sample_of_every_jump_of_a_burst(start_stack,
                                                                       stack_client):
    # 30 goals at once, run back to back as fast as MuJoCo goes: one trajectory message each,
    # reliable, every sample in it; the goals that asked carry the same in their result
    start_stack()
    assert stack_client.stack_ready(READY)
    trajectories = []
    wait_matched(stack_client.node.create_subscription(JumpTrajectory, "/jump/trajectory",
                                                       trajectories.append, KEPT_TRAJECTORIES))
    designs = [design(stack_client, l=0.02 + 0.001 * k) for k in range(30)]
    goals = [stack_client._action.send_goal_async(SimulateJump.Goal(
        design=d, settings=SimSettings(), include_trajectory=k % 2 == 0))
        for k, d in enumerate(designs)]
    assert wait_until(lambda: all(goal.done() for goal in goals))
    results = [goal.result().get_result_async() for goal in goals]
    assert wait_until(lambda: all(r.done() for r in results))
    answers = [r.result().result for r in results]
    assert all(a.success for a in answers), [a.message for a in answers]
    assert wait_until(lambda: len(trajectories) >= 30)
    by_id = {t.design_id: t for t in trajectories}
    assert sorted(by_id) == sorted(d.design_id for d in designs)
    for k, answer in enumerate(answers):
        got = by_id[answer.result.design_id]
        n = len(got.time)
        assert n >= 0.999 * answer.result.sim_time / 1e-3 and n == len(got.ground_force)
        assert all(b > a for a, b in zip(got.time, got.time[1:]))
        assert max(b - a for a, b in zip(got.time, got.time[1:])) < 2.01e-3
        assert answer.trajectory == (got if k % 2 == 0 else JumpTrajectory())


def test_a_stream_subscribed_during_a_run_is_published_from_then_on(start_stack, stack_client):
    # A stream with no reader is not published (live_streams.Stream); a reader that
    # comes during a run must start receiving within that run.
    start_stack(params={"sim_node": {"real_time_factor": 0.5}})  # a 1 m jump takes 3 s
    assert stack_client.stack_ready(READY)
    d = design(stack_client, l=1.0)
    phases = []
    goal = stack_client._action.send_goal_async(
        SimulateJump.Goal(design=d, settings=SimSettings()),
        feedback_callback=lambda msg: phases.append(msg.feedback.state.phase))
    # the run is under way, nobody reads its state
    assert wait_until(lambda: JumpState.PHASE_STROKE in phases)
    states = []
    stack_client.node.create_subscription(JumpState, "/jump/state", states.append,
                                          SENSOR_STATE)
    assert wait_until(goal.done)
    ended = goal.result().get_result_async()
    assert wait_until(ended.done)
    result = ended.result().result
    assert result.success, result.message
    ours = [s for s in states if s.design_id == d.design_id]
    assert len(ours) > 30, len(ours)  # 100 Hz of sim time, at half of real time
    last = ours[-1].header.stamp.sec + 1e-9 * ours[-1].header.stamp.nanosec
    assert ours[-1].phase >= JumpState.PHASE_LANDING and last > 1.0


def test_weak_actuator_fails_the_verdict_and_matches_its_own_force(start_stack, stack_client):
    start_stack()
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    result = stack_client.simulate(d, SimSettings(force_scale=0.9))
    assert result.success
    verdict = stack_client.verdict(d.design_id)
    assert verdict is not None and not verdict.passed
    assert "h_max" in verdict.reason
    expected = model.jump_rate_for_force(0.9 * d.force, d.mass_rate, d.total_mass,
                                         d.constants.g) * d.stroke
    assert abs(result.result.h_max / float(expected) - 1.0) < 0.005


def test_faults_are_results_and_the_node_takes_the_next_goal(start_stack, stack_client):
    start_stack()
    assert stack_client.stack_ready(READY)
    d = design(stack_client)
    broken = type(d)()
    broken.design_id = "broken"
    broken.leg_length = float("nan")
    result = stack_client.simulate(broken, SimSettings())
    assert not result.success and result.result.status == JumpResult.STATUS_REJECTED
    assert "leg_length" in result.message
    result = stack_client.simulate(d, SimSettings(force_scale=0.2))
    assert result.result.status == JumpResult.STATUS_NO_JUMP
    verdict = stack_client.verdict(d.design_id)
    assert verdict is not None and not verdict.passed
    ok = stack_client.simulate(design(stack_client), SimSettings())
    assert ok.success


def test_divergence_through_the_node_is_a_result(start_stack, stack_client):
    stack = start_stack(params={"sim_node": {"damping_ratio": 0.001}})
    assert stack_client.stack_ready(READY)
    d = design(stack_client, l=1.0)
    result = stack_client.simulate(d, SimSettings(timestep=0.05))
    assert result.result.status == JumpResult.STATUS_DIVERGED, result.message
    assert "mjWARN" in result.message
    verdict = stack_client.verdict(d.design_id)
    assert verdict is not None and not verdict.passed and "diverged" in verdict.reason
    # MuJoCo's own warning is in the node's log (pread: the nodes write on at the file's end)
    log = os.pread(stack.log_file.fileno(), 1 << 22, 0).decode(errors="replace")
    assert "[sim_node]: MuJoCo: Nan, Inf or huge value" in log
    again = stack_client.simulate(design(stack_client, l=1.0),
                                  SimSettings(landing_mode=SimSettings.LANDING_NONE))
    assert again.success, again.message


def test_cancel_half_way(start_stack, stack_client):
    start_stack(params={"sim_node": {"real_time_factor": 1.0}})
    assert stack_client.stack_ready(READY)
    d = design(stack_client, l=1.0)
    action = stack_client._action
    phases = []
    goal = action.send_goal_async(
        SimulateJump.Goal(design=d, settings=SimSettings()),
        feedback_callback=lambda msg: phases.append(msg.feedback.state.phase))
    assert wait_until(goal.done)
    handle = goal.result()
    assert wait_until(lambda: JumpState.PHASE_STROKE in phases)  # up the stroke, in real time
    handle.cancel_goal_async()
    done = threading.Event()
    result_future = handle.get_result_async()
    result_future.add_done_callback(lambda _: done.set())
    assert done.wait(DEADLINE)
    result = result_future.result().result
    assert result.result.status == JumpResult.STATUS_CANCELLED
    assert result.result.steps > 0


def test_goals_queue_in_order_and_the_node_answers_while_they_run(start_stack, stack_client):
    # Six goals at once (the sim node once had four executor threads, all then waiting on
    # its one run): they run one after another in the order sent, a queued one can be
    # cancelled before it starts, and the node serves a parameter request meanwhile.
    start_stack(params={"sim_node": {"real_time_factor": 1.0, "publish_rate": 100.0}})
    assert stack_client.stack_ready(READY)
    # 0.8 s of sim time to the apex, paced: the first run is still under way when the
    # parameter answer comes, however loaded the machine
    d = design(stack_client, l=1.0)
    settings = SimSettings(landing_mode=SimSettings.LANDING_NONE)
    parameters = stack_client.node.create_client(GetParameters, "/sim_node/get_parameters")
    assert parameters.wait_for_service(timeout_sec=DEADLINE)

    def publish_rate(timeout: float):
        answer = parameters.call_async(GetParameters.Request(names=["publish_rate"]))
        deadline = time.monotonic() + timeout
        while not answer.done() and time.monotonic() < deadline:
            time.sleep(0.005)
        return answer.result().values[0].double_value if answer.done() else None

    # a first call, unhurried: a server that has only just discovered a client may drop its
    # answer (README), and this test is about a busy node, not about discovery
    assert publish_rate(10.0) == 100.0 or publish_rate(10.0) == 100.0
    goals = [stack_client._action.send_goal_async(SimulateJump.Goal(design=d, settings=settings))
             for _ in range(6)]
    assert wait_until(lambda: all(goal.done() for goal in goals))
    handles = [goal.result() for goal in goals]
    assert all(handle.accepted for handle in handles)
    results = [handle.get_result_async() for handle in handles]
    arrived = {}  # result index -> wall time its answer came
    for i, result in enumerate(results):
        result.add_done_callback(lambda _, i=i: arrived.setdefault(i, time.monotonic()))
    handles[4].cancel_goal_async()
    assert publish_rate(10.0) == 100.0
    assert not results[0].done(), "the parameter answer waited for the first run"
    # done is set before the done callbacks run: wait for the callbacks' records too
    assert wait_until(lambda: len(arrived) == len(results))
    runs = [result.result().result.result for result in results]
    assert [run.status for run in runs] == [JumpResult.STATUS_OK] * 4 + [
        JumpResult.STATUS_CANCELLED, JumpResult.STATUS_OK]
    assert results[4].result().status == GoalStatus.STATUS_CANCELED
    jumped = [i for i in range(len(runs)) if i != 4]
    # in real time: each run took at least its sim time on the node's own wall clock
    assert all(runs[i].wall_time > 0.9 * runs[i].sim_time for i in jumped), runs
    # one at a time, in the order sent: the answers came in that order, and the last came after
    # the first by more than half the later runs' sim time (run side by side, they would all
    # come within a run of each other; an answer's delivery alone may lag by a fraction of a
    # run on a loaded machine, so no single gap is held to a run's length)
    assert sorted(jumped, key=arrived.get) == jumped, arrived
    span, later = arrived[jumped[-1]] - arrived[jumped[0]], sum(runs[i].sim_time
                                                                for i in jumped[1:])
    assert span > 0.5 * later, (span, later)
    # and stamped on the sim clock, which runs on from one run to the next: each result at the
    # end of its run, the sim time of the runs since the one before (the cancelled one's too,
    # cancelled before or just after its first step) after it
    ended = [runs[i].header.stamp.sec + 1e-9 * runs[i].header.stamp.nanosec
             for i in range(len(runs))]
    for a, b in zip(jumped, jumped[1:]):
        since = sum(runs[i].sim_time for i in range(a + 1, b + 1))
        assert abs((ended[b] - ended[a]) - since) < 1e-6, (a, b, ended, since)


def _monitor_awaits_a_run(stack_client):
    """A function that is true once the monitor's summary says it awaits a run's result."""
    summaries = []
    wait_matched(stack_client.node.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda array: summaries.extend(s for s in array.status
                                       if s.name == "monitor_node: summary"),
        RELIABLE_EVENTS))
    return lambda: any({kv.key: kv.value for kv in s.values}.get("awaited", "0") != "0"
                       for s in list(summaries))


def test_killed_sim_node_leaves_a_missing_verdict(start_stack, stack_client):
    # at a fifth of real time the 1 m jump takes 7 s: the monitor's summary, once a second,
    # says it awaits the run well before the run is over
    stack = start_stack(params={"sim_node": {"real_time_factor": 0.2},
                                "monitor_node": {"result_timeout": 1.5}})
    assert stack_client.stack_ready(READY)
    awaited = _monitor_awaits_a_run(stack_client)
    d = design(stack_client, l=1.0)
    stack_client._action.send_goal_async(SimulateJump.Goal(design=d, settings=SimSettings()))
    assert wait_until(awaited)  # the run is under way (real time), and the monitor knows it
    stack.processes["sim_node"].kill()
    verdict = stack_client.verdict(d.design_id, timeout_sec=DEADLINE)
    assert verdict is not None, "the monitor reported nothing"
    assert verdict.missing and not verdict.passed
    assert "MISSING" in verdict.reason


def test_a_monitor_started_during_a_run_reports_it_missing_and_judges_the_runs_before(
        start_stack, stack_client):
    # The monitor learns that a run is under way from the phase events, which the sim node
    # keeps (transient local) for a monitor that matches it late; a finished run's last phase
    # event (SETTLED) tells a late monitor not to wait for that run's result, and its kept
    # result is judged.
    stack = start_stack(nodes=("design_node", "sim_node"),  # a tenth of real time: the
                        params={"sim_node": {"real_time_factor": 0.1}})  # 1 m jump takes 15 s
    assert stack_client.wait_for_service(READY)
    assert stack_client._action.wait_for_server(timeout_sec=READY)
    earlier = design(stack_client, l=0.01)  # runs to its end with no monitor anywhere
    assert stack_client.simulate(earlier, SimSettings()).success
    d = design(stack_client, l=1.0)
    phases = []
    stack_client._action.send_goal_async(
        SimulateJump.Goal(design=d, settings=SimSettings()),
        feedback_callback=lambda msg: phases.append(msg.feedback.state.phase))
    assert wait_until(lambda: phases)  # the run is under way
    start_stack(nodes=("monitor_node",), params={"monitor_node": {"result_timeout": 1.5}})
    assert stack_client.wait_for_monitor(READY)
    # That is this client's discovery of the monitor; the sim node's, which brings the kept
    # phase events over, runs on its own: the monitor says when it has them.
    assert wait_until(_monitor_awaits_a_run(stack_client))
    # The earlier run's phase events and result reach the monitor with this run's (both
    # kept): it judges that run from its result, and does not report it missing. Awaited
    # before the sim node goes: the kept results come on a topic of their own, which the
    # monitor may match after the phase events' topic (a sim node with many endpoints).
    kept = stack_client.verdict(earlier.design_id, timeout_sec=DEADLINE)
    assert kept is not None and kept.passed and not kept.missing, kept
    stack.processes["sim_node"].kill()
    verdict = stack_client.verdict(d.design_id, timeout_sec=DEADLINE)
    assert verdict is not None and verdict.missing and not verdict.passed, verdict


def test_auto_mode_simulates_every_design(start_stack, stack_client):
    start_stack(params={"sim_node": {"auto_simulate": True},
                        "monitor_node": {"expect_every_design": True}})
    assert stack_client.stack_ready(READY)
    d = design(stack_client, l=0.05, j_hat=1.5, m_hat=1.0)
    verdict = stack_client.verdict(d.design_id, timeout_sec=DEADLINE)
    assert verdict is not None and verdict.passed, verdict


def test_jumpctl_jump_exit_codes_json_and_render(start_stack, stack_client, tmp_path):
    start_stack()
    assert stack_client.stack_ready(READY)  # jumpctl must find this stack, not start its own
    samples = tmp_path / "jump.csv"
    passed = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate",
                         "1.9", "--json", "--trajectory", str(samples))
    assert passed.returncode == 0, passed.stderr
    report = json.loads(passed.stdout)
    # every sample of the run, as CSV: the rise it measured is in its CoM column
    with open(samples, newline="") as table:
        rows = list(csv.DictReader(table))
    assert list(rows[0]) == ["time [s]", "phase", *(f"{field} [{convert.STATE_UNITS[field]}]"
                                                  for field in convert.STATE_FIELDS)]
    assert convert.STATE_UNITS["leg_force"] == "N" and convert.STATE_UNITS["stroke"] == "m"
    assert len(rows) >= 0.999 * report["sim"]["sim_time"] / 1e-3
    times = [float(row["time [s]"]) for row in rows]
    assert times == sorted(times) and len(set(times)) == len(times)
    com = [float(row["com_height [m]"]) for row in rows]
    lift_off = report["sim"]["t_liftoff"]
    at_lift_off = min(rows, key=lambda row: abs(float(row["time [s]"]) - lift_off))
    rise = max(com) - float(at_lift_off["com_height [m]"])
    assert abs(rise / report["sim"]["h_max"] - 1.0) < 0.01, (rise, report["sim"]["h_max"])
    phases = [row["phase"] for row in rows]
    assert [p for i, p in enumerate(phases) if i == 0 or p != phases[i - 1]] == [
        "crouched", "stroke", "flight", "landing", "settled"]
    assert float(rows[-1]["time [s]"]) == pytest.approx(report["sim"]["t_settled"], abs=1e-9)
    # the landing's impact is in it: its largest leg load is the one the run measured
    loads = [float(row["leg_force [N]"]) for row in rows]
    assert max(loads) == pytest.approx(report["sim"]["peak_leg_load_landing"], rel=1e-12)
    assert set(report) == {"design", "sim", "verdict"}
    assert report["verdict"]["passed"] is True
    assert abs(report["sim"]["h_max"] / report["design"]["h_max"] - 1.0) < 0.005
    for key in ("h_max", "v_liftoff", "e_los", "peak_leg_load_stroke", "peak_leg_load_landing"):
        assert key in report["sim"]
    failed = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate",
                         "1.9", "--force-scale", "0.9")
    assert failed.returncode == 1, failed.stderr
    assert "FAIL" in failed.stdout and "predicted" in failed.stdout
    film = tmp_path / "jump.png"
    rendered = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.01", "--mass-rate",
                           "1.9", "--render", str(film))
    assert rendered.returncode == 0, rendered.stderr
    assert film.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and film.stat().st_size > 50_000
    refused = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "-1")
    assert refused.returncode == 2 and "leg_length" in refused.stderr
    refused = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.1",
                          "--trajectory", str(tmp_path / "jump.txt"))
    assert refused.returncode == 2 and "--trajectory" in refused.stderr
    refused = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.1",
                          "--render", str(tmp_path / "jump.avi"))
    assert refused.returncode == 2 and ".gif" in refused.stderr and ".mp4" in refused.stderr
    # a video over its frame budget (3000) is known only after the run: the jump's exit stands
    too_long = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "1", "--mass-rate",
                           "1.9", "--render", str(tmp_path / "jump.mp4"), "--slow-motion", "1000")
    assert too_long.returncode == 0 and "nothing rendered" in too_long.stderr
    assert "--slow-motion" in too_long.stderr and not (tmp_path / "jump.mp4").exists()


def test_a_leg_that_buckles_in_the_push_leads_the_verdict_and_fails_strict(start_stack,
                                                                           stack_client):
    start_stack()
    assert stack_client.stack_ready(READY)
    diagnostics = []
    # matched before the jump: /diagnostics keeps nothing for a late subscriber
    wait_matched(stack_client.node.create_subscription(
        DiagnosticArray, "/diagnostics", lambda msg: diagnostics.extend(msg.status),
        RELIABLE_EVENTS))
    overloaded = ("jump", "--jump-rate", "3", "--leg-length", "0.01", "--mass-rate", "0.2",
                  "--landing", "none")
    lenient = run_jumpctl(*overloaded, "--json")
    assert lenient.returncode == 0, lenient.stderr  # the physics agreed with the prediction
    report = json.loads(lenient.stdout)
    assert report["verdict"]["passed"] and not report["verdict"]["leg_load_ok"]
    assert report["verdict"]["reason"].startswith("LEG FAILS during the push"), report
    assert report["design"]["limits_broken"] == ["stroke", "landing"]
    strict = run_jumpctl(*overloaded, "--strict")
    assert strict.returncode == 1, strict.stdout
    assert "verdict: LEG FAILS during the push" in strict.stdout
    # sized for the push, with a margin for the push's dynamic peak over F + m_l g
    sized = run_jumpctl(*overloaded, "--strict", "--sizing", "strict", "--set", "k_saf=1.05",
                        "--json")
    assert sized.returncode == 0, sized.stdout
    assert json.loads(sized.stdout)["verdict"]["leg_load_ok"] is True
    ours = report["design"]["design_id"]
    assert wait_until(lambda: any(s.hardware_id == ours for s in list(diagnostics)))
    assert [s.level for s in diagnostics if s.hardware_id == ours] == [DiagnosticStatus.ERROR], [
        (s.level, s.message) for s in diagnostics if s.hardware_id == ours]


def test_monitor_ignores_phase_events_that_arrive_after_the_result(start_stack, stack_client):
    start_stack(nodes=("monitor_node",), params={"monitor_node": {"result_timeout": 0.5}})
    node = stack_client.node
    results = node.create_publisher(JumpResult, "/jump/result", KEPT_RESULTS)
    phases = node.create_publisher(JumpState, "/jump/phase", PHASE_EVENTS)
    assert stack_client.wait_for_monitor(READY)
    assert wait_until(lambda: results.get_subscription_count() > 0
                      and phases.get_subscription_count() > 0)
    summaries = []
    wait_matched(node.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda array: summaries.extend(s for s in array.status
                                       if s.name == "monitor_node: summary"),
        RELIABLE_EVENTS))
    result = JumpResult(design_id="late-phase", status=JumpResult.STATUS_OK)
    result.design.design_id = "late-phase"
    results.publish(result)
    verdict = stack_client.verdict("late-phase")
    assert verdict is not None and not verdict.missing  # judged (it fails: an empty design)
    # a stale event of that run (the two topics are not ordered), from the middle of the run
    phases.publish(JumpState(design_id="late-phase", phase=JumpState.PHASE_FLIGHT))
    # three summaries later, a second apart on the monitor's clock: four timeouts of 0.5 s
    # have passed on it, so a re-armed deadline would have fired by now
    heard = len(summaries)
    assert wait_until(lambda: len(summaries) >= heard + 3)
    assert not stack_client.verdict("late-phase", timeout_sec=0.0).missing
    # a new run of the same design (it starts crouched) is watched again
    phases.publish(JumpState(design_id="late-phase", phase=JumpState.PHASE_CROUCHED))
    assert wait_until(lambda: stack_client.verdict("late-phase", timeout_sec=0.1).missing), \
        "the new run's missing result was not reported"


def test_jumpctl_up_serves_until_interrupted_and_leaves_no_process(stack_client, tmp_path):
    import os
    import pathlib
    import signal
    import subprocess

    root = pathlib.Path(__file__).resolve().parents[1]
    params = tmp_path / "stack.yaml"  # the launch file's format; --param overrides it
    params.write_text("monitor_node:\n  ros__parameters:\n    landing_load_tolerance: 0.03\n"
                      "    h_max_tolerance: 0.02\n")
    bag = tmp_path / "stack"
    # its stderr, which the nodes share, into a file: a pipe nobody reads could fill and block
    said = open(tmp_path / "up.err", "w+")
    up = subprocess.Popen([str(root / "jumpctl"), "up", "--params-file", str(params),
                           "--param", "monitor_node:h_max_tolerance=0.01",
                           "--param", "sim_node:real_time_factor=1.0",  # a jump of 0.7 s
                           "--record", str(bag) + ".mcap"],
                          stdout=subprocess.PIPE, stderr=said, text=True,
                          start_new_session=True)
    watchdog = threading.Timer(60.0, lambda: os.killpg(up.pid, signal.SIGKILL))
    watchdog.start()  # a stack that never says it is up ends the wait below, not the run
    try:
        assert stack_client.stack_ready(READY), "jumpctl up did not bring the stack up"
        getter = stack_client.node.create_client(GetParameters, "/monitor_node/get_parameters")
        assert getter.wait_for_service(timeout_sec=10.0)
        answer = getter.call_async(GetParameters.Request(
            names=["landing_load_tolerance", "h_max_tolerance"]))
        assert stack_client.wait(answer, 10.0)
        assert [v.double_value for v in answer.result().values] == [0.03, 0.01]
        children = subprocess.run(["pgrep", "-P", str(up.pid)], capture_output=True,
                                  text=True).stdout.split()
        assert len(children) == 4, children  # design, sim, monitor and sweep node processes
        # until it says it is up: the recorder has matched the nodes' publishers ("recording
        # into", said first) and jumpctl's daemon serves
        said_first = []
        for line in up.stdout:
            said_first.append(line)
            if "jump stack up" in line:
                break
        assert any("recording into" in line for line in said_first), said_first
        d = design(stack_client)
        assert stack_client.simulate(d, SimSettings()).success
        assert stack_client.verdict(d.design_id) is not None
        # jumpctl jump is answered by jumpctl up's daemon, the same report as its own client's
        served = run_jumpctl("jump", "--jump-rate", "0.92", "--leg-length", "0.1",
                             "--mass-rate", "1.9", "--json")
        assert served.returncode == 0, served.stderr
        # with the action's feedback, relayed by the daemon: a line a phase (no terminal)
        phases = [line.split()[2] for line in served.stderr.splitlines()
                  if line.startswith("jump ")]
        assert phases == ["crouched", "stroke", "flight", "landing", "settled"], served.stderr
        served = json.loads(served.stdout)
        # a call the daemon answers needs neither numpy nor rclpy nor MuJoCo (most of its
        # cost was their imports)
        light = subprocess.run(
            [sys.executable, "-c", "import sys; from jump_sim_pkg.cli.main import main; "
             "status = main(['jump', '--jump-rate', '0.92', '--leg-length', '0.1', '--json']); "
             "print(sorted(m for m in ('numpy', 'rclpy', 'mujoco') if m in sys.modules), "
             "file=sys.stderr); sys.exit(status)"], capture_output=True, text=True, timeout=60.0)
        assert light.returncode == 0, light.stderr
        assert light.stderr.splitlines()[-1] == "[]", light.stderr  # (rclpy: no daemon)
        light = json.loads(light.stdout)
        assert served["verdict"]["h_max_rel_error"] == pytest.approx(
            stack_client.verdict(d.design_id).h_max_rel_error, abs=1e-12)
        time.sleep(1.5)  # the verdict's /diagnostics status and a summary reach the recorder
        up.send_signal(signal.SIGINT)
        assert up.wait(timeout=60.0) == 0
        for pid in children:
            with pytest.raises(ProcessLookupError):
                os.kill(int(pid), 0)
        said.seek(0)
        said = said.read()
        assert f"jumpctl daemon: jump of design {served['design']['design_id']}, exit 0" in said
        # the stack's recording of the runs: their designs, results, trajectories and verdicts
        assert "recorded" in said
        recorded: dict[str, list] = {}
        for message in read_ros2_messages(str(bag / "stack.mcap")):
            recorded.setdefault(message.channel.topic, []).append(message.ros_msg)
        ids = [d.design_id, served["design"]["design_id"], light["design"]["design_id"]]
        for topic in ("/jump/design", "/jump/result", "/jump/trajectory", "/jump/verdict"):
            assert [m.design_id for m in recorded.get(topic, [])] == ids, (
                topic, {t: len(m) for t, m in recorded.items()})
        assert any(s.name == "monitor_node: summary" for a in recorded["/diagnostics"]
                   for s in a.status)
    finally:
        watchdog.cancel()
        if up.poll() is None:
            os.killpg(up.pid, signal.SIGKILL)
            up.wait()


def test_jumpctl_discovers_a_stack_that_has_no_daemon_past_a_stale_socket(start_stack,
                                                                          stack_client):
    # a stack started without jumpctl up (as ros2 launch starts one) has no daemon; the socket
    # file of one that was killed is left behind: jumpctl discovers the stack itself
    import socket

    from jump_sim_pkg.cli.daemon import socket_path

    import pathlib
    import pty
    import subprocess

    start_stack(params={"sim_node": {"real_time_factor": 1.0}})  # a 1 m jump takes 1.5 s
    assert stack_client.stack_ready(READY)
    stale = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    with contextlib.suppress(FileNotFoundError):  # an earlier daemon's, killed: the same case
        os.unlink(socket_path("/"))
    stale.bind(socket_path("/"))
    stale.close()  # the file stays, nobody listens
    # stderr on a terminal: the paced jump's feedback as one live line, rewritten in place
    terminal, terminal_end = pty.openpty()
    try:
        run = subprocess.Popen([str(pathlib.Path(__file__).resolve().parents[1] / "jumpctl"),
                                "jump", "--jump-rate", "0.92", "--leg-length", "1.0",
                                "--mass-rate", "1.9", "--json"],
                               stdout=subprocess.PIPE, stderr=terminal_end, text=True)
        os.close(terminal_end)
        watchdog = threading.Timer(120.0, run.kill)  # a hung jumpctl ends the read below
        watchdog.start()
        said = b""
        with contextlib.suppress(OSError):  # EIO: the terminal's last writer has gone
            while chunk := os.read(terminal, 65536):  # read as it comes: a full one blocks
                said += chunk
        out, _ = run.communicate(timeout=10.0)
        watchdog.cancel()
        assert run.returncode == 0, said
        report = json.loads(out)
        assert report["verdict"]["passed"] is True
        assert stack_client.verdict(report["design"]["design_id"]) is not None  # this stack's
        # each state over the one before (anything else said on stderr passed over)
        lines = [line for line in said.decode().split("\r\x1b[K") if line.startswith("jump ")]
        times = [float(line.split()[4]) for line in lines]
        # every phase change, and at least one state every 0.1 s of wall time between: 1.5 s
        assert len(lines) >= 15 and times == sorted(times), lines
        assert lines[-1].split()[2] == "settled" and lines[-1].endswith("\r\n"), lines[-1]
    finally:
        os.close(terminal)
        os.unlink(socket_path("/"))


def test_the_robot_is_described_and_drawn_for_rviz_on_the_sim_clock(start_stack, stack_client):
    import mujoco
    from std_msgs.msg import String
    from visualization_msgs.msg import Marker, MarkerArray
    from jump_stack_pkg.wire import MARKERS_QOS, ROBOT_DESCRIPTION_QOS

    # at 50 Hz of sim time, and paced at real time: an unpaced run is 30x real time, faster
    # than a Python subscriber on a busy machine takes even a 50 Hz best-effort stream (a
    # fresh clone's make test beside another once got 7 of some 30 arrays)
    start_stack(params={"sim_node": {"joint_state_rate": 50.0, "real_time_factor": 1.0}})
    assert stack_client.stack_ready(READY)
    descriptions, arrays, phases = [], [], []
    node = stack_client.node
    wait_matched(node.create_subscription(String, "/robot_description", descriptions.append,
                                          ROBOT_DESCRIPTION_QOS),
                 node.create_subscription(MarkerArray, "/jump/markers", arrays.append,
                                          MARKERS_QOS),
                 node.create_subscription(JumpState, "/jump/phase", phases.append,
                                          PHASE_EVENTS))
    # The markers go out only while the sim node sees a reader, and its discovery of this one
    # runs on its own time: a first jump, until markers of it arrive, is that event.
    warm = stack_client.simulate(design(stack_client, l=0.1), SimSettings())
    assert warm.success and wait_until(lambda: arrays)
    end_of_warm = warm.result.header.stamp.sec + 1e-9 * warm.result.header.stamp.nanosec
    d = design(stack_client, l=0.1)
    result = stack_client.simulate(d, SimSettings())
    assert result.success, result.message
    assert wait_until(lambda: descriptions)
    arrays = [a for a in arrays if a.markers[0].header.stamp.sec
              + 1e-9 * a.markers[0].header.stamp.nanosec > end_of_warm]  # this jump's
    # the URDF of the robot that jumped, read back by MuJoCo's URDF reader
    urdf = mujoco.MjModel.from_xml_string(descriptions[-1].data)
    assert abs(urdf.body("leg").mass[0] / d.leg_mass - 1.0) < 1e-9
    assert abs(urdf.body("body").mass[0] / d.body_mass - 1.0) < 1e-9
    assert {urdf.joint(i).name for i in range(urdf.njnt)} == {"leg_z", "stroke"}
    # the markers: leg and body in `world`, on the state stream's clock, rising with the jump
    assert len(arrays) > 10
    stamp = lambda h: h.stamp.sec + 1e-9 * h.stamp.nanosec  # noqa: E731
    leg = [a.markers[0] for a in arrays]
    body = [a.markers[1] for a in arrays]
    assert {m.type for m in leg} == {Marker.CYLINDER} and {m.type for m in body} == {Marker.CUBE}
    assert {m.header.frame_id for m in leg + body} == {"world"}
    times = [stamp(m.header) for m in leg]
    assert all(b > a for a, b in zip(times, times[1:]))
    # within the run's phase events (reliable, kept): from CROUCHED to SETTLED
    assert wait_until(lambda: any(p.design_id == d.design_id
                                  and p.phase == JumpState.PHASE_SETTLED for p in phases))
    ours = [stamp(p.header) for p in phases if p.design_id == d.design_id]
    assert ours and ours[0] - 1e-9 <= times[0] and times[-1] <= ours[-1] + 1e-9
    assert abs(leg[0].scale.z / d.leg_length - 1.0) < 1e-12
    rise = max(m.pose.position.z for m in leg) - leg[0].pose.position.z
    assert rise > 0.5 * d.predicted_h_max
    assert all(b.pose.position.z > l.pose.position.z + 0.5 * d.leg_length
               for l, b in zip(leg, body))


def test_a_sim_node_that_hands_its_robots_to_a_robot_state_publisher_says_what_went_wrong(
        start_stack, stack_client):
    # Told that a robot_state_publisher owns robot_description (as the launch file tells it
    # on a full install), the sim node publishes none itself. Its describer here is a real
    # node whose parameter service refuses robot_description (it declares none), as
    # robot_state_publisher refuses a URDF it cannot parse: missing at first, then started.
    from std_msgs.msg import String
    from jump_stack_pkg.wire import ROBOT_DESCRIPTION_QOS

    start_stack(nodes=("design_node", "sim_node"),
                params={"sim_node": {"robot_state_publisher": "monitor_node"}})
    assert stack_client.wait_for_service(READY)
    assert stack_client._action.wait_for_server(timeout_sec=READY)
    node = stack_client.node
    descriptions, statuses = [], []
    node.create_subscription(String, "/robot_description", descriptions.append,
                             ROBOT_DESCRIPTION_QOS)
    wait_matched(node.create_subscription(
        DiagnosticArray, "/diagnostics", lambda array: statuses.extend(
            s for s in array.status if s.name == "sim_node: simulation"), RELIABLE_EVENTS))

    def status_when(done) -> DiagnosticStatus:
        assert wait_until(lambda: statuses and done(statuses[-1])), statuses[-1:]
        return statuses[-1]

    assert stack_client.simulate(design(stack_client), SimSettings()).success
    missing = status_when(lambda s: {v.key: v.value for v in s.values}.get("runs") == "1")
    assert missing.level == DiagnosticStatus.WARN  # and the run went on: OK
    assert "robot_description: /monitor_node/set_parameters not there" in missing.message
    assert {v.key: v.value for v in missing.values}["OK"] == "1"
    # the run's URDF, held, goes to the describer once it is there (its answer: refused)
    start_stack(nodes=("monitor_node",))
    refused = status_when(lambda s: "refused" in s.message)
    assert "robot_description: monitor_node refused the run's URDF: " in refused.message
    assert node.count_publishers("/robot_description") == 0 and not descriptions


def test_every_node_reports_its_status_every_second(start_stack, stack_client):
    start_stack(nodes=("design_node", "sim_node", "monitor_node", "sweep_node"))
    assert stack_client.stack_ready(READY)
    arrays = []
    wait_matched(stack_client.node.create_subscription(DiagnosticArray, "/diagnostics",
                                                       arrays.append, RELIABLE_EVENTS))
    d = design(stack_client)
    assert stack_client.simulate(d, SimSettings()).success
    names = ("design_node: design service", "sim_node: simulation", "monitor_node: summary",
             "sweep_node: sweeps")

    def by_name() -> dict:
        statuses = {}
        for array in list(arrays):
            for status in array.status:
                stamp = array.header.stamp.sec + 1e-9 * array.header.stamp.nanosec
                statuses.setdefault(status.name, []).append((stamp, status))
        return statuses

    # three of each since the run (its figures in them), a second apart on each node's clock
    after = len(arrays)
    assert wait_until(lambda: all(len([1 for a in arrays[after:] for s in a.status
                                       if s.name == name]) >= 3 for name in names))
    statuses = by_name()
    for name in names:
        seen = statuses[name]
        gaps = [b - a for (a, _), (b, _) in zip(seen, seen[1:])]
        # a timer that fires late fires the next on its own schedule: the mean is the period
        assert all(0.0 < gap < 3.0 for gap in gaps), (name, gaps)
        assert abs(sum(gaps) / len(gaps) - 1.0) < 0.25, (name, gaps)
        assert seen[-1][1].hardware_id == "/" + name.split(":")[0]
    values = lambda name: {kv.key: kv.value for kv in statuses[name][-1][1].values}  # noqa: E731
    # 1, or 2 where the client asked again after a second unanswered (a loaded machine)
    assert values("design_node: design service")["designed"] in ("1", "2")
    sim = values("sim_node: simulation")
    assert (sim["runs"], sim["OK"], sim["queued"]) == ("1", "1", "0")
    assert sim["robot_description"] == "published"  # by the sim node: no robot_state_publisher
    assert float(sim["sim_clock"]) > 0.3  # the 0.1 m jump's sim time has passed on it
    assert values("sweep_node: sweeps")["sweeps"] == "0"


def test_under_sim_time_a_design_is_stamped_at_the_start_of_the_run_that_follows(start_stack,
                                                                                stack_client):
    # /clock stops at a run's end, where the next run starts: a design node on sim time
    # stamps a design asked for between two runs at the next run's start
    start_stack(params={"design_node": {"use_sim_time": True}})
    assert stack_client.stack_ready(READY)
    # until the design node hears /clock (its subscription and the sim node's publisher
    # discover each other on their own time): before that its clock reads 0
    ran = stack_client.simulate(design(stack_client), SimSettings())
    for _ in range(5):
        assert ran.success
        time.sleep(0.5)  # the last /clock reaches the design node
        second = design(stack_client, l=0.2)
        answer = stack_client.simulate(second, SimSettings(), include_trajectory=True)
        if second.stamp.sec or second.stamp.nanosec:
            break
        ran = answer
    assert second.stamp == ran.result.header.stamp  # the run before's end on the sim clock
    assert second.stamp == answer.trajectory.start  # its own run's start


def test_the_monitor_s_summary_goes_on_under_sim_time_with_no_clock(start_stack, stack_client):
    # with use_sim_time, /clock ticks only during a jump: the summary and the missing-result
    # check run on the wall clock, and a monitor before any jump still reports every second
    start_stack(nodes=("monitor_node",), params={"monitor_node": {"use_sim_time": True}})
    assert stack_client.wait_for_monitor(READY)
    summaries = []
    stack_client.node.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda array: summaries.extend(s for s in array.status
                                       if s.name == "monitor_node: summary"), RELIABLE_EVENTS)
    assert wait_until(lambda: len(summaries) >= 2), summaries
