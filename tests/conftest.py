"""Fixtures that start real nodes in real processes, and stop every one of them."""

import subprocess
import tempfile

import pytest

from jump_sim_pkg.stack import Stack


@pytest.fixture
def start_stack():
    """start_stack(nodes, params) starts nodes (each its own process); all stop at teardown."""
    stacks = []
    logs = []

    def start(nodes=("design_node", "sim_node", "monitor_node"), params=None):
        log = tempfile.TemporaryFile()
        logs.append(log)
        stack = Stack(nodes=nodes, params=params, log_file=log).start()
        stacks.append(stack)
        return stack

    yield start
    for stack in stacks:
        stack.stop()
    for log in logs:
        log.close()


@pytest.fixture
def stack_client():
    from jump_sim_pkg.client import StackClient

    client = StackClient("test_client")
    yield client
    client.close()


def run_jumpctl(*args, timeout=120.0) -> subprocess.CompletedProcess:
    """Run ./jumpctl as a user does, in its own process."""
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    return subprocess.run([str(root / "jumpctl"), *args], capture_output=True, text=True,
                          timeout=timeout)
