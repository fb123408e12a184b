"""Faults and hostile neighbours: the launcher's children die with it, Ctrl-C to a terminal's
process group stops the stack cleanly, a second stack in one domain is refused, and the
command line refuses bad output paths and parameters before any work, in one line."""

import os
import pathlib
import signal
import subprocess
import time

import pytest

from conftest import DEADLINE, run_jumpctl, wait_matched, wait_until

ROOT = pathlib.Path(__file__).resolve().parents[1]
READY = 60.0  # [s] (a loaded 2-core machine)


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(child) for child in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = pathlib.Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().split()[2] == "Z")  # a zombie is gone


def _start_up(stack_client, **popen) -> tuple[subprocess.Popen, list[int]]:
    up = subprocess.Popen([str(ROOT / "jumpctl"), "up"], stdin=subprocess.DEVNULL,
                          start_new_session=True, **popen)
    assert stack_client.stack_ready(READY), "jumpctl up did not bring the stack up"
    children = _children(up.pid)
    assert len(children) == 4, children
    return up, children


def test_nodes_die_with_a_launcher_killed_by_sigkill(stack_client):
    up, children = _start_up(stack_client, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        up.send_signal(signal.SIGKILL)
        up.wait(timeout=60)
        deadline = time.monotonic() + 60.0
        while any(_alive(pid) for pid in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [pid for pid in children if _alive(pid)], "orphaned nodes"
    finally:
        for pid in children:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


def test_ctrl_c_to_the_process_group_stops_the_stack_without_a_traceback(stack_client,
                                                                         tmp_path):
    log = (tmp_path / "up.log").open("w+")
    up, children = _start_up(stack_client, stdout=log, stderr=subprocess.STDOUT)
    try:
        os.killpg(up.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        assert up.wait(timeout=60) == 0
        deadline = time.monotonic() + 60.0
        while any(_alive(pid) for pid in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [pid for pid in children if _alive(pid)]
        log.seek(0)
        text = log.read()
        assert "Traceback" not in text and "KeyboardInterrupt" not in text, text
    finally:
        if up.poll() is None:
            os.killpg(up.pid, signal.SIGKILL)
        for pid in children:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


def test_a_second_stack_in_the_same_domain_is_refused_naming_the_running_one(start_stack,
                                                                            stack_client):
    start_stack(nodes=("design_node", "sim_node", "monitor_node", "sweep_node"))
    assert stack_client.stack_ready(READY) and stack_client.sweep_ready(READY)
    # a longer look than the default 4 s: a new process here now and then discovers a running
    # node only after 2-3 s, and this test is about the refusal, not the look's length
    second = subprocess.Popen([str(ROOT / "jumpctl"), "up"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, start_new_session=True,
                              env=dict(os.environ, JUMP_STACK_PROBE="45"))
    try:
        stdout, stderr = second.communicate(timeout=60)
    finally:
        if second.poll() is None:  # it started a stack after all: stop it, then fail
            os.killpg(second.pid, signal.SIGINT)
            stdout, stderr = second.communicate(timeout=30)
    second.stderr = stderr
    assert second.returncode == 2, second.stderr
    # every node of the running stack named, not only the first one discovery found
    assert "design_node, monitor_node, sim_node, sweep_node already running" in second.stderr
    assert "Traceback" not in second.stderr


@pytest.mark.parametrize("args, named", [
    (["jump", "--jump-rate", "1", "--leg-length", "0.1", "--render", "/nonexistent/d/x.png"],
     "--render"),
    (["jump", "--jump-rate", "1", "--leg-length", "0.1", "--render", "x.txt"], "--render"),
    (["jump", "--jump-rate", "1", "--leg-length", "0.1", "--render", ""], "--render"),
    (["jump", "--jump-rate", "1", "--leg-length", "0.1", "--render", "/tmp"], "--render"),
    (["up", "--param", "foo"], "--param"),
    (["up", "--param", "bogus_node:x=1"], "--param"),
    (["plot", "--out", "/proc/nope"], "--out"),
])
def test_bad_command_lines_exit_2_with_one_line_and_no_traceback(args, named):
    done = run_jumpctl(*args, timeout=60.0)
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = [line for line in done.stderr.splitlines() if line.startswith("jumpctl:")]
    assert len(lines) == 1 and named in lines[0], done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("field, tamper", [
    ("total_mass", lambda d: setattr(d, "total_mass", 100.0 * d.total_mass)),
    # finite: a non-finite or overflowing figure is refused at the sim's door (the next test)
    ("buckling_load", lambda d: setattr(d, "buckling_load", 1e3 * d.buckling_load)),
    ("predicted_h_max", lambda d: setattr(d, "predicted_h_max", 2.0 * d.predicted_h_max)),
])
def test_a_design_that_contradicts_itself_fails_by_name(start_stack, stack_client, field,
                                                        tamper):
    from jump_msgs_defs.msg import SimSettings
    from jump_msgs_defs.srv import ComputeDesign

    start_stack()
    assert stack_client.stack_ready(READY)
    design = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.01,
                                                       mass_rate=1.9)).design
    design.design_id += "-tampered"
    tamper(design)
    settings = SimSettings(landing_mode=SimSettings.LANDING_NONE)
    assert stack_client.simulate(design, settings).success  # the robot itself jumps fine
    verdict = stack_client.verdict(design.design_id, timeout_sec=10.0)
    assert verdict is not None and not verdict.passed
    assert field in verdict.reason and "contradicts itself" in verdict.reason, verdict.reason
    # judged against the robot that was simulated: its real buckling load, its real h_max
    assert 0.0 < verdict.buckling_load < 1.0 and abs(verdict.h_max_rel_error) < 5e-4


def test_a_client_gives_up_on_a_run_whose_sim_node_was_killed(start_stack, stack_client):
    import threading
    from jump_msgs_defs.msg import SimSettings
    from jump_msgs_defs.srv import ComputeDesign

    stack = start_stack(params={"sim_node": {"real_time_factor": 0.05},
                                "monitor_node": {"result_timeout": 3.0}})
    assert stack_client.stack_ready(READY)
    design = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=1.0,
                                                       mass_rate=1.9)).design
    answer, states = [], []
    caller = threading.Thread(target=lambda: answer.append(stack_client.simulate(
        design, SimSettings(), timeout_sec=600.0, on_feedback=states.append)))
    caller.start()
    assert wait_until(lambda: states)  # under way, paced at a twentieth of real time
    stack.processes["sim_node"].kill()
    caller.join(DEADLINE)
    # given up on the monitor's word (its 3 s) or on the server's leaving the graph (3 s),
    # whichever comes first, and not on its own 600 s
    assert answer == [None], answer
    failure = stack_client.last_failure
    assert "the run is gone: MISSING" in failure or "left the ROS graph" in failure, failure


def test_a_slow_healthy_run_is_not_reported_missing(start_stack, stack_client):
    from jump_msgs_defs.msg import JumpVerdict, SimSettings
    from jump_msgs_defs.srv import ComputeDesign
    from jump_stack_pkg.wire import VERDICT_QOS, VERDICT_TOPIC

    start_stack(params={"sim_node": {"real_time_factor": 0.25},
                        "monitor_node": {"result_timeout": 1.5}})
    assert stack_client.stack_ready(READY)
    verdicts = []
    wait_matched(stack_client.node.create_subscription(JumpVerdict, VERDICT_TOPIC,
                                                       verdicts.append, VERDICT_QOS))
    design = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=1.0,
                                                       mass_rate=1.9)).design
    # its rise alone takes 1.7 s of wall time at a quarter of real time: longer than 1.5 s
    result = stack_client.simulate(design, SimSettings(landing_mode=SimSettings.LANDING_NONE))
    assert result is not None and result.success, stack_client.last_failure
    verdict = stack_client.verdict(design.design_id, timeout_sec=DEADLINE)
    assert verdict is not None and verdict.passed, verdict
    ours = [v for v in verdicts if v.design_id == design.design_id]
    assert ours and not any(v.missing for v in ours), [v.reason for v in ours]


def test_64_goals_at_once_through_one_client_are_all_answered_and_judged(start_stack,
                                                                          stack_client):
    import copy
    from concurrent.futures import ThreadPoolExecutor
    from jump_msgs_defs.msg import SimSettings
    from jump_msgs_defs.srv import ComputeDesign

    start_stack()
    assert stack_client.stack_ready(READY)
    design = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.1,
                                                       mass_rate=1.9)).design
    settings = SimSettings(landing_mode=SimSettings.LANDING_NONE)

    def jump(i: int):
        mine = copy.deepcopy(design)
        mine.design_id = f"{design.design_id}-{i}"
        result = stack_client.simulate(mine, settings, timeout_sec=120.0)
        return mine.design_id, result

    with ThreadPoolExecutor(64) as pool:
        answers = list(pool.map(jump, range(64)))
    lost = [design_id for design_id, result in answers if result is None]
    assert not lost, (len(lost), stack_client.last_failure)
    assert all(result.success for _, result in answers)
    verdicts = [stack_client.verdict(design_id, timeout_sec=DEADLINE)
                for design_id, _ in answers]
    assert all(v is not None and v.passed for v in verdicts), [
        (design_id, v and v.reason) for (design_id, _), v in zip(answers, verdicts)
        if v is None or not v.passed]


# the robot's own figures, and one it is only judged by (its margins P_buc / load were inf)
@pytest.mark.parametrize("field", ["leg_length", "body_mass", "force", "buckling_load"])
def test_a_goal_whose_magnitudes_overflow_is_refused_by_field_not_reported_ok(
        start_stack, stack_client, field):
    from jump_msgs_defs.msg import JumpResult, SimSettings
    from jump_msgs_defs.srv import ComputeDesign
    start_stack()
    assert stack_client.stack_ready(READY)
    response = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.1,
                                                         mass_rate=1.9))
    assert response.success, response.message
    design = response.design
    setattr(design, field, 1e308)  # finite, and far past what the sim computes with
    action = stack_client.simulate(design, SimSettings(), timeout_sec=DEADLINE)
    assert action is not None, stack_client.last_failure
    assert not action.success
    assert action.result.status == JumpResult.STATUS_REJECTED != JumpResult.STATUS_OK
    assert action.result.message.startswith(f"design.{field}: 1e+308 is beyond"), (
        action.result.message)
    # and the sim node goes on: a good design jumps
    good = stack_client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.1,
                                                     mass_rate=1.9)).design
    ran = stack_client.simulate(good, SimSettings(landing_mode=SimSettings.LANDING_NONE),
                                timeout_sec=DEADLINE)
    assert ran is not None and ran.success, stack_client.last_failure


# A few hundred bytes that expand to 9^9 strings once walked (the "billion laughs"), and
# nesting past Python's recursion limit, in a declared parameter's value: both refused before
# anything starts, naming the file.
_ALIAS_BOMB = ("sim_node:\n  ros__parameters:\n    real_time_factor: [&a [x, x, x, x, x, x, x, x, x]"
               + "".join(f", &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]"
                         for i in range(8)) + "]\n")


@pytest.mark.parametrize("text, reason", [
    (_ALIAS_BOMB, "aliases are not allowed"),
    ("sim_node:\n  ros__parameters:\n    real_time_factor: " + "[" * 5000 + "]" * 5000 + "\n",
     "nested deeper than"),
])
def test_a_params_file_bomb_is_refused_by_name_before_anything_starts(tmp_path, text, reason):
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(text)
    done = run_jumpctl("up", "--params-file", str(bomb), timeout=120.0)
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = [line for line in done.stderr.splitlines() if line.startswith("jumpctl:")]
    assert len(lines) == 1, done.stderr
    assert "--params-file" in lines[0] and str(bomb) in lines[0] and reason in lines[0], lines
    assert "Traceback" not in done.stderr


def test_a_stopped_daemon_is_said_of_never_waited_on_silently():
    """SIGSTOP of `jumpctl up` (its daemon): the kernel still accepts connections, so a caller
    hears nothing. Stopped before a call, `jumpctl jump` says so and runs the jump without it;
    stopped during one, the call ends saying the daemon went silent, long before the jump's
    own bound (600 s)."""
    from jump_sim_pkg.cli import daemon

    # paced, so that a jump lasts long enough (some 14 s) to stop the daemon during it
    up = subprocess.Popen([str(ROOT / "jumpctl"), "up", "--param",
                           "sim_node:real_time_factor=0.05"], stdin=subprocess.DEVNULL,
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                          start_new_session=True)
    jump = ["jump", "--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate", "1.9",
            "--landing", "none"]
    try:
        assert wait_until(lambda: daemon.call("", {"command": "ping"}) == {"pong": True},
                          timeout=2 * DEADLINE), "jumpctl up's daemon never answered"
        os.kill(up.pid, signal.SIGSTOP)
        try:
            done = run_jumpctl(*jump, timeout=600.0)
        finally:
            os.kill(up.pid, signal.SIGCONT)
        assert done.returncode == 0, done.stderr
        assert "did not answer within" in done.stderr, done.stderr
        assert "finding the stack without it" in done.stderr, done.stderr
        assert wait_until(lambda: daemon.call("", {"command": "ping"}) == {"pong": True}), \
            "the daemon did not serve again after SIGCONT"

        caller = subprocess.Popen([str(ROOT / "jumpctl"), *jump], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True)
        said = []
        try:
            for line in caller.stderr:  # the daemon relays the jump's phases as it runs
                said.append(line)
                if line.startswith("jump ") and "stroke" in line:
                    break
            assert any("stroke" in line for line in said), said
            os.kill(up.pid, signal.SIGSTOP)
            said.extend(caller.stderr)
            assert caller.wait(timeout=10 * DEADLINE) != 0, said
        finally:
            os.kill(up.pid, signal.SIGCONT)
            if caller.poll() is None:
                caller.kill()
        assert any(f"went silent for {daemon.SILENCE_TIMEOUT:g} s" in line
                   for line in said), said
    finally:
        if up.poll() is None:
            os.killpg(up.pid, signal.SIGINT)
            try:
                up.wait(timeout=DEADLINE)
            except subprocess.TimeoutExpired:
                os.killpg(up.pid, signal.SIGKILL)
                up.wait()


def test_jumpctl_down_stops_a_stack_started_elsewhere_and_says_when_there_is_none(
        stack_client):
    up, children = _start_up(stack_client, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        from jump_sim_pkg.cli import daemon
        assert wait_until(lambda: daemon.call("", {"command": "ping"}) == {"pong": True},
                          timeout=2 * DEADLINE), "jumpctl up's daemon never answered"
        done = run_jumpctl("down", timeout=2 * DEADLINE)
        assert done.returncode == 0, done.stderr
        assert f"stopped (jumpctl up, pid {up.pid})" in done.stderr, done.stderr
        assert up.wait(timeout=DEADLINE) == 0  # a clean stop, as on Ctrl-C
        assert wait_until(lambda: not [pid for pid in children if _alive(pid)])
        again = run_jumpctl("down", timeout=DEADLINE)
        assert again.returncode == 1 and "no `jumpctl up` of this user serves" in again.stderr
    finally:
        if up.poll() is None:
            os.killpg(up.pid, signal.SIGKILL)
        for pid in children:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
