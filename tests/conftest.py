"""Fixtures that start real nodes in real processes, and stop every one of them."""

import subprocess
import tempfile

import pytest

from jump_sim_pkg.ros.stack import Stack


# [s] for any event a test waits on: a loaded 2-core machine (a second `make test` beside this
# one) has taken over 10 s for what a quiet one does in 1; a test that passes waits far less.
DEADLINE = 60.0


def wait_until(ready, timeout: float = DEADLINE) -> bool:
    """Look at ready() until it is true or timeout passes; its last answer, as a bool."""
    from jump_stack_pkg.client import poll_until
    return bool(poll_until(ready, timeout))


def wait_matched(*subscriptions, timeout: float = DEADLINE) -> None:
    """Every subscription matched with a publisher of its topic: what a test waits for before
    the work whose messages it reads."""
    assert wait_until(lambda: all(s.get_publisher_count() > 0 for s in subscriptions),
                      timeout), [s.topic_name for s in subscriptions
                                 if s.get_publisher_count() == 0]


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Keep each phase's report on the test item, for fixtures to see how the test went."""
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"report_{report.when}", report)


@pytest.fixture
def start_stack(request):
    """start_stack(nodes, params, namespace) starts nodes (each its own process); all stop at
    teardown.

    When the test failed, the nodes' own logs are printed at teardown (pytest shows them
    under "Captured stdout teardown"): what the nodes said is often the cause.
    """
    stacks = []
    logs = []

    def start(nodes=("design_node", "sim_node", "monitor_node"), params=None, namespace=""):
        log = tempfile.TemporaryFile()
        logs.append(log)
        stack = Stack(nodes=nodes, params=params, log_file=log, namespace=namespace).start()
        stacks.append(stack)
        return stack

    yield start
    for stack in stacks:
        stack.stop()
    report = getattr(request.node, "report_call", None)
    for log in logs:
        if report is not None and report.failed:
            log.seek(0)
            print(f"--- node log ---\n{log.read().decode(errors='replace')}")
        log.close()


@pytest.fixture
def stack_client():
    from jump_stack_pkg.client import StackClient

    client = StackClient("test_client")
    yield client
    client.close()


def run_jumpctl(*args, timeout=120.0) -> subprocess.CompletedProcess:
    """Run ./jumpctl as a user does, in its own process."""
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    return subprocess.run([str(root / "jumpctl"), *args], capture_output=True, text=True,
                          timeout=timeout)
