"""`jumpctl up`: the whole stack in the foreground until Ctrl-C, with jumpctl's daemon serving
it and, if asked, a recording of everything it publishes."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import time
from typing import TYPE_CHECKING, Optional

from jump_sim_pkg.ros.stack import START_WAIT, Stack, running_stack_nodes
from jump_stack_pkg.client import full_namespace
from jump_stack_pkg.wire import DIAGNOSTICS_TOPIC

if TYPE_CHECKING:  # run_foreground imports it late, once the stack is up
    from jump_sim_pkg.cli.daemon import Daemon


def _wait_until_up(stack: "Stack") -> list[str]:
    """Wait until every node of the stack is past its start-up checks; the names of those
    whose process ended first (a node refuses a parameter out of its range by ending)."""
    from jump_stack_pkg.client import RosClient
    with RosClient("jump_stack_start", background=False, handle_signals=False,
                   namespace=stack.namespace) as probe:
        deadline = time.monotonic() + START_WAIT
        while time.monotonic() < deadline:
            dead = stack.dead()
            if dead:
                return dead
            if all(_past_its_checks(probe.node, name) for name in stack.nodes):
                return []
            time.sleep(0.05)
    return stack.dead()


def _past_its_checks(probe, name: str) -> bool:
    """Whether node `name` (in the probe's namespace) has its /diagnostics publisher, which
    every node of the stack makes only after its parameters are declared and checked: a node
    is in the graph from its first line, and one that then refuses a value ends after it."""
    try:
        topics = probe.get_publisher_names_and_types_by_node(name, probe.get_namespace())
    except Exception:  # noqa: BLE001 - not (yet) in the graph: rclpy's NodeNameNonExistentError
        return False
    return any(topic == DIAGNOSTICS_TOPIC for topic, _ in topics)


def _print_already_running(running: list[str], namespace: str) -> None:
    """Refuse a second stack: name the nodes that already answer in this ROS domain and
    namespace, and how to start this one beside them."""
    domain = os.environ.get("ROS_DOMAIN_ID", "0")
    print(f"jump stack: refused: {', '.join(running)} already running in ROS domain "
          f"{domain}, namespace {full_namespace(namespace)}; stop that stack, or start "
          f"this one in another namespace (--namespace) or ROS_DOMAIN_ID", file=sys.stderr)


def _start_daemon(daemon: "Daemon") -> None:
    """Start jumpctl's daemon; one that cannot start is reported, not fatal (the calls then
    discover the stack themselves)."""
    why_not = daemon.start()
    if why_not:
        print(f"jump stack: jumpctl's daemon did not start ({why_not}); jumpctl calls "
              "discover the stack themselves", file=sys.stderr)


def _until_a_node_ends(stack: "Stack") -> int:
    """Watch the running stack until one of its nodes ends; returns the exit status, 1."""
    while True:
        dead = stack.dead()
        if dead:
            print(f"jump stack: {', '.join(dead)} ended; stopping the rest", file=sys.stderr)
            return 1
        time.sleep(0.2)


def run_foreground(auto: bool, params: dict[str, dict], namespace: str = "",
                   record: Optional[str] = None) -> int:
    """Run the stack in `namespace` until Ctrl-C (or SIGTERM) or until a node dies, recording
    everything it publishes into the new bag `record` if given; returns an exit status (2: a
    stack already runs in this ROS domain and namespace, whose every goal two stacks would
    answer)."""
    def interrupt(*_) -> None:
        raise KeyboardInterrupt()

    # Explicitly, also where the shell started us with SIGINT ignored (a background job); set
    # before anything starts, so that a Ctrl-C at any point stops what has started (the probes
    # leave signals to these handlers).
    signal.signal(signal.SIGINT, interrupt)
    signal.signal(signal.SIGTERM, interrupt)
    try:
        running = running_stack_nodes(namespace=namespace)
    except KeyboardInterrupt:
        return 0
    if running:
        _print_already_running(running, namespace)
        return 2
    if auto:
        params.setdefault("sim_node", {})["auto_simulate"] = True
        params.setdefault("monitor_node", {})["expect_every_design"] = True
    stack = Stack(params=params, namespace=namespace)
    recording = contextlib.ExitStack()
    daemon = None
    try:
        stack.start()
        failed = _wait_until_up(stack)
        if failed:
            print(f"jump stack: refused: {', '.join(failed)} did not start (a parameter it "
                  f"refused? its message is above); stopping the rest", file=sys.stderr)
            return 2
        if record:
            recording.enter_context(_recording(record, stack.namespace, stack.full_names()))
        from jump_sim_pkg.cli.daemon import Daemon
        daemon = Daemon(stack.namespace)
        _start_daemon(daemon)
        where = f" in {stack.namespace}" if stack.namespace != "/" else ""
        print(f"jump stack up{where}: {', '.join(stack.nodes)}"
              f"{' (auto: every design is simulated)' if auto else ''}; Ctrl-C stops it",
              flush=True)
        return _until_a_node_ends(stack)
    except KeyboardInterrupt:
        return 0
    finally:
        if daemon is not None:
            daemon.close()
        recording.close()  # the bag is finished before the nodes go
        stack.stop()


@contextlib.contextmanager
def _recording(path: str, namespace: str, nodes):
    """A Recorder of the stack in `namespace` on a node of its own, while open, from when it
    has heard every one of `nodes` (fully qualified names); says what it recorded when it
    closes."""
    from jump_stack_pkg.client import RosClient
    from jump_sim_pkg.ros.record import Recorder
    with RosClient("jump_stack_recorder", background=True, handle_signals=False,
                   namespace=namespace) as client:
        with Recorder(client.node, path) as recorder:
            if not recorder.wait_ready(nodes, 2 * START_WAIT):  # matched, then heard
                print("jump stack: the recorder did not hear from every node within "
                      f"{2 * START_WAIT:g} s; recording what it has", file=sys.stderr)
            print(f"jump stack: recording into {recorder.folder}", flush=True)
            yield recorder
        print(f"jump stack: {recorder.summary()}", file=sys.stderr)
