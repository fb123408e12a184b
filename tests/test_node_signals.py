"""A node stopped at any moment of its start-up exits 0 with nothing on stderr but its own
log lines: no traceback, no "Exception ignored". Each case starts one node as jumpctl up does
and signals it after a delay; the delays run from the interpreter's first milliseconds
through the imports, rclpy.init, the node's construction and its executor's, to spinning."""

import signal
import tempfile

import pytest

from jump_sim_pkg.ros.stack import NODES, Stack

# [ms] from the node's start to its signal: dense where start-up is quick, sparse through the
# imports (about a second here) and the construction after them.
DELAYS_MS = (0, 10, 20, 30, 40, 60, 80, 100, 150, 200, 300, 400, 500, 700, 900, 1200, 1500,
             1800, 2200, 2600, 3200)
EXIT_DEADLINE = 60.0  # [s] a loaded 2-core machine still stops a node well within this
CASES = [(delay, list(NODES)[i % len(NODES)], (signal.SIGINT, signal.SIGTERM)[i % 2])
         for i, delay in enumerate(DELAYS_MS)]


def _wait_ms(ms: int) -> None:
    # The delay is what the test varies, not a wait for an event.
    import time
    time.sleep(ms / 1000.0)


@pytest.mark.parametrize("delay_ms,node,signum", CASES,
                         ids=[f"{d}ms-{n}-{signal.Signals(s).name}" for d, n, s in CASES])
def test_a_node_signalled_during_start_up_exits_quietly(delay_ms, node, signum):
    with tempfile.TemporaryFile() as log:
        stack = Stack(nodes=[node], log_file=log).start()
        process = stack.processes[node]
        try:
            _wait_ms(delay_ms)
            process.send_signal(signum)
            code = process.wait(timeout=EXIT_DEADLINE)
        finally:
            stack.stop()
        log.seek(0)
        text = log.read().decode(errors="replace")
    assert code == 0, f"exit {code}\n{text}"
    for bad in ("Traceback", "Exception ignored", "KeyboardInterrupt", "RCLError"):
        assert bad not in text, text


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM],
                         ids=lambda s: signal.Signals(s).name)
def test_a_node_started_as_ros2_run_starts_it_stops_quietly_once_up(signum):
    # No signals held from its exec: threads that its imports start (numpy's) may take the
    # signal, which the node's handler then records as a stop like the others.
    import subprocess
    import sys
    import time
    node = subprocess.Popen([sys.executable, "-m", NODES["monitor_node"]],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    try:
        import os
        import select
        deadline = time.monotonic() + EXIT_DEADLINE
        said = b""
        while b"[monitor_node]: checking" not in said and time.monotonic() < deadline:
            if select.select([node.stderr], [], [], 0.5)[0]:  # its start line: spinning next
                chunk = os.read(node.stderr.fileno(), 65536)
                if not chunk:
                    break
                said += chunk
        assert b"[monitor_node]: checking" in said, said
        node.send_signal(signum)
        code = node.wait(timeout=EXIT_DEADLINE)
        rest = node.stderr.read().decode(errors="replace")
    finally:
        if node.poll() is None:
            node.kill()
    assert code == 0, (code, rest)
    for bad in ("Traceback", "Exception ignored", "KeyboardInterrupt"):
        assert bad not in rest, rest
