"""The stack's nodes started and stopped, each in a process of its own, and what they are
given checked first: parameters (`--param`, a params file), the namespace, a stack already
running there. `jumpctl up` (cli/up.py) runs them in the foreground until Ctrl-C; on a full
ROS 2 install `ros2 launch jump_sim_pkg jump_stack.launch.py` starts the same nodes.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from typing import Optional

from jump_design_pkg.plain_yaml import load_plain_yaml
from jump_stack_pkg.client import full_names, full_namespace
from jump_stack_pkg.runtime import PARENT_PID_ENV, hold_stop_signals, release_stop_signals
from jump_sim_pkg.core.outcome import LANDING_NAMES
from jump_stack_pkg.wire import COMMON_PARAMETERS, NODE_NAMES, NODE_PARAMETERS

NODES = {
    "design_node": "jump_design_pkg.design_node",
    "sim_node": "jump_sim_pkg.ros.sim_node",
    "monitor_node": "jump_sim_pkg.ros.monitor_node",
    "sweep_node": "jump_sim_pkg.ros.sweep_node",
    # not one of the stack's own (NODE_NAMES): a controller for runs under outside control
    "reference_controller": "jump_sim_pkg.ros.reference_controller",
}


def _ros_value(value) -> str:
    """A value as `--ros-args -p` reads it (YAML): a float keeps its decimal point, so that a
    node that declares a double gets one; a string is quoted."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return "'" + value.replace("'", "''") + "'"
    return str(value)


def _node_environment() -> dict[str, str]:
    """The environment of a started node: this one, with discovery on this machine unless the
    caller opened it (ROS_AUTOMATIC_DISCOVERY_RANGE set to SUBNET, say)."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    env[PARENT_PID_ENV] = str(os.getpid())
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


class Stack:
    """Starts nodes as child processes, in `namespace` (the root by default), and stops every
    one of them again."""

    def __init__(self, nodes=NODE_NAMES, params: Optional[dict[str, dict]] = None,
                 log_file=None, namespace: str = "") -> None:
        self.nodes = list(nodes)
        self.params = params or {}
        self.log_file = log_file
        self.namespace = full_namespace(namespace)  # ValueError before anything starts
        self.processes: dict[str, subprocess.Popen] = {}

    def start(self) -> "Stack":
        for name in self.nodes:
            args = [sys.executable, "-m", NODES[name], "--ros-args", "-r",
                    f"__ns:={self.namespace}"]
            for key, value in self.params.get(name, {}).items():
                args += ["-p", f"{key}:={_ros_value(value)}"]
            # A session of its own: a terminal's Ctrl-C reaches the launcher alone, which
            # then stops each node once (stop()); the node also dies with the launcher.
            # It starts with the stop signals held, so that a stop in its first moments
            # waits for run_node to take it instead of meeting Python half started.
            hold_stop_signals()
            try:
                self.processes[name] = subprocess.Popen(
                    args, stdin=subprocess.DEVNULL, stdout=self.log_file,
                    stderr=self.log_file, env=_node_environment(), start_new_session=True)
            finally:
                release_stop_signals()
        return self

    def full_names(self) -> list[str]:
        """The nodes' fully qualified names: /NS/sim_node, ..."""
        return full_names(self.namespace, self.nodes)

    def dead(self) -> list[str]:
        """Names of the nodes whose process has ended."""
        return [name for name, proc in self.processes.items() if proc.poll() is not None]

    def stop(self, timeout: float = 5.0) -> None:
        """SIGTERM every node, wait, then SIGKILL whatever is left; never leaves a process.

        Each node started with its stop signals held takes SIGTERM, at whatever point of its
        start-up, on its own stop-signal thread (runtime.StopSignals) and exits quietly."""
        for proc in self.processes.values():
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + timeout
        for proc in self.processes.values():
            try:
                proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        self.processes.clear()

    def __enter__(self) -> "Stack":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def _typed(option: str, node: str, name: str, text: str):
    """A --param value as the type its node declares; ValueError says why not."""
    kind = {**NODE_PARAMETERS[node], **COMMON_PARAMETERS}.get(name)
    if kind is None:
        raise ValueError(f"{option}: {node} has no parameter {name!r}; it has "
                         f"{', '.join(sorted(NODE_PARAMETERS[node]))}")
    if kind is bool:
        if text.lower() not in ("true", "false"):
            raise ValueError(f"{option}: {name} is true or false, got {text!r}")
        return text.lower() == "true"
    if kind is str:
        if name == "landing_mode" and text not in LANDING_NAMES:
            raise ValueError(f"{option}: landing_mode is one of "
                             f"{', '.join(LANDING_NAMES)}, got {text!r}")
        return text
    try:
        value = kind(text)  # an integer where a double is declared is that double
    except ValueError:
        raise ValueError(f"{option}: {name} is {'an integer' if kind is int else 'a number'}"
                         f", got {text!r}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{option}: {name} must be finite, got {text!r}")
    return value


# The stack's nodes have some thirty parameters in all: a file beyond this is not one of theirs,
# and is refused before it is parsed.
PARAMS_FILE_MAX_BYTES = 256 * 1024  # [B]


def load_params_file(path: str) -> dict[str, dict]:
    """A ROS 2 parameters YAML file (what `ros2 launch jump_sim_pkg jump_stack.launch.py
    params_file:=FILE` and `--ros-args --params-file FILE` take) as {node: {name: value}}:
    top-level keys are node names or `/**` (every node), each with `ros__parameters`. Checked
    as --param items are, before anything starts; ValueError names the file, the node, the
    parameter and the reason."""
    try:
        with open(path, "rb") as stream:
            data = stream.read(PARAMS_FILE_MAX_BYTES + 1)
        if len(data) > PARAMS_FILE_MAX_BYTES:
            raise ValueError(f"--params-file {path}: larger than {PARAMS_FILE_MAX_BYTES} "
                             "bytes; a parameters file of this stack is a few hundred")
        text = data.decode("utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ValueError(f"--params-file {path}: {error}") from None
    document = load_plain_yaml(text, f"--params-file {path}", "a ROS 2 parameters file")
    if not isinstance(document, dict):
        raise ValueError(f"--params-file {path}: expected NODE: {{ros__parameters: ...}}")
    params: dict[str, dict] = {}
    for key, section in document.items():
        name = str(key).lstrip("/")
        targets = list(NODE_NAMES) if name == "**" else [name]
        if name != "**" and name not in NODE_NAMES:
            raise ValueError(f"--params-file {path}: unknown node {key!r}; the nodes are "
                             f"{', '.join(NODE_NAMES)} (or /** for all)")
        values = section.get("ros__parameters") if isinstance(section, dict) else None
        if not isinstance(values, dict):
            raise ValueError(f"--params-file {path}: {key}: expected ros__parameters: {{...}}")
        for param, value in values.items():
            if not any(param in {**NODE_PARAMETERS[node], **COMMON_PARAMETERS}
                       for node in targets):
                raise ValueError(f"--params-file {path}: {key}: no node has a parameter "
                                 f"{param!r}")
            for node in targets:
                declared = {**NODE_PARAMETERS[node], **COMMON_PARAMETERS}
                if param not in declared and name == "**":
                    continue  # a wildcard's parameter is for the nodes that have it
                label = f"--params-file {path}: {key}: {param}"
                text = str(value).lower() if isinstance(value, bool) else str(value)
                typed = _typed(label, node, param, text)
                # As rcl reads the file for the nodes: an integer is no double (rclpy refuses
                # `joint_state_rate: 100`, wants 100.0), and no string a number; but PyYAML
                # reads 6.9e10 as a string where rcl reads a double.
                wrong = (isinstance(value, bool) != isinstance(typed, bool)
                         or (isinstance(typed, str) and not isinstance(value, str))
                         or (isinstance(typed, float) and isinstance(value, int))
                         or (type(typed) is int and isinstance(value, str)))
                if wrong:
                    raise ValueError(f"{label}: is {declared[param].__name__}, got {value!r}"
                                     + (f" (write {float(value)!r})"
                                        if isinstance(typed, float) else ""))
                params.setdefault(node, {})[param] = typed
    return params


def stack_params(items: list[str], params_file: Optional[str] = None) -> dict[str, dict]:
    """The parameters of a stack from a params file (if any) and NODE:NAME=VALUE items over
    it; ValueError as load_params_file and parse_params say."""
    params = load_params_file(params_file) if params_file else {}
    for node, values in parse_params(items).items():
        params.setdefault(node, {}).update(values)
    return params


def parse_params(items: list[str]) -> dict[str, dict]:
    """NODE:NAME=VALUE items into {node: {name: value}}, each value of the type its node
    declares; ValueError names the item and the reason (an unknown node or parameter, a value
    of the wrong type). The nodes check ranges themselves when they start."""
    params: dict[str, dict] = {}
    for item in items:
        node, sep, rest = item.partition(":")
        name, eq, value = rest.partition("=")
        if not sep or not eq or node not in NODE_NAMES or not name:
            raise ValueError(f"--param {item!r}: expected NODE:NAME=VALUE with NODE one of "
                             f"{', '.join(NODE_NAMES)}")
        params.setdefault(node, {})[name] = _typed(f"--param {item!r}", node, name, value)
    return params


# How long a starting stack looks for one already running in its ROS domain [s]: a new
# process here discovers a running node after 0.15 s, or, when Fast DDS's first announcements
# are missed, after 1.8-2.9 s (12 tries); a stack seen only later is not caught. The
# environment variable JUMP_STACK_PROBE (seconds) sets it.
DISCOVERY_PROBE = 4.0  # [s]


def probe_seconds() -> float:
    """How long to look for a running stack before starting one [s] (DISCOVERY_PROBE)."""
    try:
        return max(0.0, float(os.environ.get("JUMP_STACK_PROBE", DISCOVERY_PROBE)))
    except ValueError:
        return DISCOVERY_PROBE


# Once a probe has found one node of a stack, how much longer it looks for the others [s]:
# discovery finds a graph's nodes one after another, within about a second here.
NAMES_SETTLE = 3.0  # [s]


def running_stack_nodes(timeout_sec: Optional[float] = None, namespace: str = "") -> list[str]:
    """The stack's nodes that this ROS domain already has in `namespace`: by name in the
    graph, or by the service or action each serves there (endpoints can be discovered before
    node names are)."""
    from jump_stack_pkg.client import RosClient
    from jump_stack_pkg.wire import DESIGN_SERVICE, SIMULATE_ACTION, SWEEP_ACTION
    served_by = {DESIGN_SERVICE: "design_node",
                 f"{SIMULATE_ACTION}/_action/send_goal": "sim_node",
                 f"{SWEEP_ACTION}/_action/send_goal": "sweep_node"}
    with RosClient("jump_stack_probe", background=False, handle_signals=False,
                   namespace=namespace) as probe:
        deadline = time.monotonic() + (probe_seconds() if timeout_sec is None else timeout_sec)
        while True:
            seen = set(probe.nodes_seen(NODE_NAMES))
            seen |= {node for name, node in served_by.items()
                     if probe.node.count_services(name) > 0}  # servers, not clients
            if seen == set(NODE_NAMES) or time.monotonic() >= deadline:
                return sorted(seen)
            if seen:  # a stack is there: the rest of its nodes are found soon after
                deadline = min(deadline, time.monotonic() + NAMES_SETTLE)
            time.sleep(0.05)


START_WAIT = 30.0  # [s] for every started node to be in the ROS graph


def check_record(path: Optional[str]) -> None:
    """Refuse a --record bag that cannot be written (ValueError says why), before anything
    starts."""
    if path is not None:
        from jump_sim_pkg.ros.record import bag_folder
        bag_folder(path)
