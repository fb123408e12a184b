"""The /jump/sweep action end to end: a sweep node in a process of its own, a client in this
one; feedback arrives, the result has every row in order, and the monitor judged every row."""

import threading

from jump_msgs_defs.action import SimulateSweep
from jump_msgs_defs.msg import JumpResult, SimSettings

from conftest import DEADLINE, wait_until

from jump_sim_pkg.core import sweep
from jump_sim_pkg.core.jump import Landing, SimConfig

READY = 60.0  # [s] (a loaded 2-core machine)
NODES = ("sim_node", "monitor_node", "sweep_node")


def no_landing_goal(**fields) -> SimulateSweep.Goal:
    goal = SimulateSweep.Goal(workers=1, **fields)
    goal.settings.landing_mode = SimSettings.LANDING_NONE
    return goal


def test_a_sweep_goal_reports_each_row_and_the_monitor_judges_every_one(start_stack,
                                                                       stack_client):
    start_stack(nodes=NODES)
    assert stack_client.wait_for_monitor(READY)
    goal = no_landing_goal(leg_length=[0.01, 0.02], jump_rate=[0.92], mass_rate=[1.9, 40.0])
    feedback = []
    result = stack_client.sweep(goal, on_feedback=feedback.append, timeout_sec=120.0)
    assert result is not None and result.success, result
    assert (result.rows_total, result.rows_done, result.rows_passed) == (4, 4, 2)
    # feedback is a topic of its own, reliable but not ordered with the result's service
    # (at most every 0.1 s, sweep_node.FEEDBACK_PERIOD, and with the last row)
    assert wait_until(lambda: feedback and feedback[-1].rows_done == 4)
    done = [f.rows_done for f in feedback]
    assert done[0] >= 1 and done[-1] == 4 and all(b > a for a, b in zip(done, done[1:]))
    assert feedback[-1].rows_failed == 2 and feedback[-1].rows_total == 4
    assert feedback[-1].last_result.design_id == result.results[-1].design_id
    statuses = [r.status for r in result.results]
    assert statuses == [JumpResult.STATUS_OK, JumpResult.STATUS_REJECTED] * 2
    assert "mass_rate" in result.results[1].message
    ids = [r.design_id for r in result.results]
    assert len(set(ids)) == 4 and [v.design_id for v in result.verdicts] == ids
    # each row is the library's row for that point
    alone = sweep.run_point(sweep.DesignPoint(leg_length=0.02, jump_rate=0.92, mass_rate=1.9),
                            sweep.SweepSettings(config=SimConfig(sample_period=0.0,
                                                                 landing=Landing.NONE)))
    assert result.results[2].h_max == alone["sim"]["h_max"]
    assert result.results[2].design.leg_diameter == alone["design"]["d"]
    for row, own in zip(result.results, result.verdicts):  # the monitor judged every row
        verdict = stack_client.verdict(row.design_id, timeout_sec=DEADLINE)
        assert verdict is not None, row.design_id
        assert verdict.passed == own.passed
        if row.status == JumpResult.STATUS_OK:  # the same figures as the sweep's own verdict
            assert verdict.h_max_rel_error == own.h_max_rel_error
            assert verdict.measured_e_los == own.measured_e_los


def test_a_bad_grid_is_refused_with_its_field_named(start_stack, stack_client):
    start_stack(nodes=("sweep_node",))
    for goal, field in [(no_landing_goal(leg_length=[], jump_rate=[1.0]), "leg_length"),
                        (no_landing_goal(leg_length=[0.1], jump_rate=[float("nan")]),
                         "jump_rate"),
                        (no_landing_goal(leg_length=[0.1] * 200, jump_rate=[1.0] * 100),
                         "grid")]:
        result = stack_client.sweep(goal, timeout_sec=30.0)
        assert result is not None and not result.success
        assert result.message.startswith(field), result.message
        assert result.rows_done == 0


def test_cancelling_a_sweep_returns_the_rows_done(start_stack, stack_client):
    start_stack(nodes=("sweep_node",))
    goal = no_landing_goal(leg_length=[1.0] * 40, jump_rate=[0.92], mass_rate=[1.9])
    first = threading.Event()
    results = []
    worker = threading.Thread(target=lambda: results.append(stack_client.sweep(
        goal, on_feedback=lambda f: first.set(), timeout_sec=120.0)))
    worker.start()
    assert first.wait(60.0), "no feedback"
    stack_client.last_sweep_goal.cancel_goal_async()
    worker.join(60.0)
    result = results[0]
    assert result is not None and not result.success and result.message.startswith("cancelled")
    assert 1 <= result.rows_done < 40 and len(result.results) == result.rows_done


def test_a_goal_may_name_only_the_schedulers_and_workers_the_node_allows(start_stack,
                                                                          stack_client):
    """Dask's protocol carries pickles: a scheduler a peer names is code the node would run.
    Port 9 (discard) on this machine has no Dask scheduler: a node that tried to connect
    would answer with Dask's connection error, not with the refusal."""
    allowed = "tcp://127.0.0.1:9"
    start_stack(nodes=("sweep_node",), params={"sweep_node": {
        "allowed_schedulers": f"tcp://127.0.0.1:8, {allowed}", "max_workers": 2}})
    base = dict(leg_length=[0.1], jump_rate=[0.92], mass_rate=[1.9])
    for goal, field, says in [
            (SimulateSweep.Goal(scheduler="tcp://10.255.255.1:8786", **base), "scheduler",
             "allowed_schedulers parameter (tcp://127.0.0.1:8, tcp://127.0.0.1:9)"),
            (SimulateSweep.Goal(workers=64, **base), "workers", "at most 2 local workers")]:
        result = stack_client.sweep(goal, timeout_sec=60.0)
        assert result is not None and not result.success
        assert result.message.startswith(field) and says in result.message, result.message
        assert result.rows_done == 0
    # an allowed one is tried: no scheduler there, so a connection failure, reported
    result = stack_client.sweep(SimulateSweep.Goal(scheduler=allowed, **base),
                                timeout_sec=120.0)
    assert result is not None and not result.success
    assert result.message.startswith("scheduler: ") and "allowed" not in result.message, \
        result.message


def test_a_goal_answered_after_its_client_gave_up_is_cancelled_not_run_for_nobody():
    import pathlib
    import queue
    import subprocess
    import sys

    from jump_stack_pkg.client import GOAL_ANSWER_WAIT, StackClient

    server = subprocess.Popen([sys.executable, str(pathlib.Path(__file__).with_name(
        "late_goal_answer_server.py")), "/late_goal"], stdout=subprocess.PIPE, text=True)
    said: "queue.SimpleQueue[str]" = queue.SimpleQueue()
    threading.Thread(target=lambda: [said.put(line) for line in server.stdout],
                     daemon=True).start()
    try:
        with StackClient("test_late_goal", namespace="/late_goal") as client:
            probe = SimulateSweep.Goal(leg_length=[0.1], jump_rate=[0.92], workers=999)
            assert wait_until(lambda: client.sweep(probe) is None
                              and client.last_failure == "the sweep node refused the goal",
                              timeout=4 * DEADLINE), "the server never answered a probe"
            result = client.sweep(no_landing_goal(leg_length=[0.1], jump_rate=[0.92]),
                                  timeout_sec=60.0)
            assert result is None
            assert client.last_failure == (f"no sweep node accepted the goal within "
                                           f"{GOAL_ANSWER_WAIT:g} s")
            # the server accepts it later; the client, still spinning, cancels it then
            assert said.get(timeout=DEADLINE).strip() == "cancelled"
    finally:
        server.kill()
        server.wait(timeout=DEADLINE)
