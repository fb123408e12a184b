"""The calls jumpctl makes to the stack: a design request from the command line, the stack
it goes through (a running one, or one started for the call), one jump designed, simulated and
judged, and the recorded variants of a jump and a sweep. jumpctl's daemon makes the same
calls (run_jump_call) through its own client."""

from __future__ import annotations

import contextlib
import math
import subprocess
import sys
import time
from typing import Optional

from jump_design_pkg.errors import Refused
from jump_design_pkg.quantities import CONSTANT_FIELDS, OPTIONAL_CONSTANTS, SIZINGS
from jump_msgs_defs.msg import JumpResult, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_sim_pkg.cli.checks import namespace_of
from jump_sim_pkg.cli.output import progress, write_trajectory
from jump_sim_pkg.core.outcome import CONTROL_NAMES, LANDING_NAMES

EXIT_OK, EXIT_FAILED, EXIT_REFUSED = 0, 1, 2
DISCOVERY_WAIT = 1.0  # how long a running stack has to answer before one is started [s]


def design_request(args) -> ComputeDesign.Request:
    """A ComputeDesign request from the command line; Refused names a bad --set."""
    request = ComputeDesign.Request(jump_rate=args.jump_rate or 0.0, leg_length=args.leg_length,
                                    mass_rate=args.mass_rate or 0.0,
                                    force_mass_rate=getattr(args, "force_mass_rate", 0.0) or 0.0,
                                    sizing=SIZINGS.index(getattr(args, "sizing", "paper")),
                                    solve_foot=bool(getattr(args, "solve_foot", False)))
    for item in getattr(args, "set", None) or []:
        name, eq, text = item.partition("=")
        if not eq or name not in CONSTANT_FIELDS:
            raise Refused.of(f"--set {item!r}: expected NAME=VALUE with NAME one of "
                          f"{' '.join(CONSTANT_FIELDS)}")
        try:
            value = float(text)
        except ValueError:
            raise Refused.of(f"--set {name}: not a number: {text!r}") from None
        if value == 0.0 and CONSTANT_FIELDS[name] in OPTIONAL_CONSTANTS:
            raise Refused.of(f"--set {name}: 0 cannot be asked for: a request's 0 takes the "
                          f"design node's own {name} (none unless its parameter sets one), "
                          f"so leave --set {name} out")
        if value == 0.0 or not math.isfinite(value):
            raise Refused.of(f"--set {name}: must be a finite non-zero number, got {text!r}")
        setattr(request.constants, CONSTANT_FIELDS[name], value)
    _motor_request(request, getattr(args, "motor", None), getattr(args, "ratio", None))
    return request


def _motor_request(request: ComputeDesign.Request, motor: Optional[str],
                   ratio: Optional[float]) -> None:
    """--motor NAME|FILE.yaml and --ratio N|optimal into the request; Refused says why."""
    if motor is None:
        if ratio is not None:
            raise Refused.of("--ratio: needs --motor (the ideal actuator has no transmission)")
        return
    from jump_design_pkg.catalog import load_motor
    from jump_design_pkg.convert import fill_motor_msg
    fill_motor_msg(request.motor, load_motor(motor, "--motor"))
    request.use_motor = True
    request.ratio = 0.0 if ratio is None else float(ratio)


@contextlib.contextmanager
def stack_for_call(client, nodes: tuple[str, ...], ready, params: Optional[dict] = None):
    """Yield with `nodes` serving: a running stack where one answers, else one for this call.

    A stack whose nodes are in the ROS graph but not yet all discovered is waited for, not
    duplicated: two design services or sim nodes in one domain would answer the same call (two
    monitors, two verdicts per jump). Discovery of a running node can take 3 s here, so the
    graph is watched for as long as `jumpctl up` looks (stack.probe_seconds()) before a stack
    is started for this call.
    """
    from jump_stack_pkg.client import poll_until
    from jump_sim_pkg.ros.stack import START_WAIT, probe_seconds
    if ready(DISCOVERY_WAIT):
        yield
        return
    poll_until(lambda: bool(client.nodes_seen(nodes)),
               max(0.0, probe_seconds() - DISCOVERY_WAIT), client.context)
    seen = client.nodes_seen(nodes)
    if seen:
        if not ready(START_WAIT):
            raise RuntimeError(f"{', '.join(seen)} running, but the rest of {', '.join(nodes)} "
                               f"did not answer within {START_WAIT:g} s")
        yield
        return
    from jump_sim_pkg.ros.stack import Stack
    with Stack(nodes=nodes, params=params, log_file=subprocess.DEVNULL,
               namespace=client.node.get_namespace()):
        if not ready(START_WAIT):
            raise RuntimeError(f"started {', '.join(nodes)} but they did not come up within "
                               f"{START_WAIT:g} s")
        yield


def call_design(client, request: ComputeDesign.Request) -> dict:
    """The design as a dict; Refused with the service's message when it says no."""
    response = client.design(request, timeout_sec=10.0)
    if response is None:
        raise RuntimeError("the design service did not answer within 10 s")
    if not response.success:
        raise Refused.of(response.message)
    return response


def verdict_dict(verdict) -> dict:
    """A JumpVerdict's fields as the JSON object's "verdict" (None: no verdict came)."""
    if verdict is None:
        return {"passed": False, "missing": True, "reason": "no verdict from the monitor"}
    return {field: getattr(verdict, field) for field in verdict.get_fields_and_field_types()
            if field not in ("header", "design_id")}


def jump_report(design: dict, result: JumpResult, verdict) -> dict:
    """The JSON object of `jumpctl jump`: design, sim and verdict."""
    from jump_sim_pkg.ros.convert import result_to_dict
    return {"design": design, "sim": result_to_dict(result), "verdict": verdict_dict(verdict)}


# A jump's arguments as jumpctl's daemon takes them (the JSON object `jumpctl jump` sends, its
# parsed command line): each name's kind and its value when absent (REQUIRED: none). A JSON
# number may come as an int. The generated message code takes a float field's value as a
# float and nothing else (an int there aborted the whole launcher), so every value is checked
# and converted here, before any message is built.
REQUIRED = object()
NUMBER, TEXT, FLAG, TEXTS = "a number", "a string", "true or false", "a list of strings"
JUMP_ARGS: dict[str, tuple[str, object]] = {
    "command": (TEXT, "jump"), "jump_rate": (NUMBER, None), "leg_length": (NUMBER, REQUIRED),
    "mass_rate": (NUMBER, 0.0), "force_mass_rate": (NUMBER, 0.0), "set": (TEXTS, None),
    "sizing": (TEXT, "paper"), "solve_foot": (FLAG, False), "motor": (TEXT, None),
    "ratio": (NUMBER, None), "json": (FLAG, False), "force_scale": (NUMBER, None),
    "landing": (TEXT, None), "render": (TEXT, None), "slow_motion": (NUMBER, 1.0),
    "trajectory": (TEXT, None), "strict": (FLAG, False), "record": (TEXT, None),
    "namespace": (TEXT, ""), "control": (TEXT, None), "control_rate": (NUMBER, None),
    "no_lockstep": (FLAG, False), "command_timeout": (NUMBER, None), "controller": (TEXT, None),
}


def jump_args_of(values: dict):
    """A jump request's arguments as the namespace run_jump_call takes, each of its kind
    (JUMP_ARGS; an int taken as a float); Refused names the first that is not, is missing,
    or is not one of jumpctl's."""
    import argparse
    unknown = sorted(set(values) - set(JUMP_ARGS))
    if unknown:
        raise Refused(f"args.{unknown[0]}", "not an argument of jumpctl jump")
    out = {}
    for name, (kind, default) in JUMP_ARGS.items():
        value = values.get(name, default)
        if value is REQUIRED:
            raise Refused(f"args.{name}", "missing")
        out[name] = None if value is None and default is None else _of_kind(name, kind, value)
    if out["sizing"] not in SIZINGS:
        raise Refused("args.sizing", f"must be one of {', '.join(SIZINGS)}, got {out['sizing']!r}")
    for name, names in (("landing", LANDING_NAMES), ("control", CONTROL_NAMES)):
        if out[name] is not None and out[name] not in names:
            raise Refused(f"args.{name}", f"must be one of {', '.join(names)}, got "
                                          f"{out[name]!r}")
    if out["render"] is not None and out["control"] == "external":
        raise Refused("args.render", RENDER_NOT_EXTERNAL)
    return argparse.Namespace(**out)


# Why a jump under outside control is not filmed.
RENDER_NOT_EXTERNAL = ("films the jump again in this process, under the sim's own control; "
                       "not a controller's (--control external): --trajectory or --record "
                       "keep that one")


def jump_settings(args) -> SimSettings:
    """A jump's SimSettings from its arguments: each one given, the sim node's parameter for
    each one not (0, DEFAULT, "")."""
    settings = SimSettings(force_scale=args.force_scale or 0.0)
    if args.landing is not None:
        settings.landing_mode = int(LANDING_NAMES[args.landing])
    if args.control is not None:
        settings.control = int(CONTROL_NAMES[args.control])
    settings.control_rate = args.control_rate or 0.0
    settings.command_timeout = args.command_timeout or 0.0
    settings.lockstep = SimSettings.LOCKSTEP_OFF if args.no_lockstep else 0
    settings.controller = args.controller or ""
    return settings


def _of_kind(name: str, kind: str, value):
    """value as its kind; Refused naming args.<name> where it is not that."""
    ok = {NUMBER: isinstance(value, (int, float)) and not isinstance(value, bool),
          TEXT: isinstance(value, str), FLAG: isinstance(value, bool),
          TEXTS: isinstance(value, list) and all(isinstance(v, str) for v in value)}[kind]
    if not ok:
        raise Refused(f"args.{name}", f"must be {kind}, got {type(value).__name__} "
                                      f"{str(value)[:60]!r}")
    if kind == NUMBER:
        try:
            return float(value)
        except OverflowError:
            raise Refused(f"args.{name}", "a number too large for a float") from None
    return value


def run_jump_call(client, args, on_state=None) -> tuple[int, dict]:
    """Design, simulate and judge one jump through a ready stack; (exit status, report).
    on_state(state dict), if given, gets the action's feedback as the jump runs."""
    from jump_design_pkg import convert as design_convert
    response = call_design(client, design_request(args))
    settings = jump_settings(args)
    trajectory_file = getattr(args, "trajectory", None)
    from jump_sim_pkg.ros.convert import state_to_dict
    action_result = client.simulate(
        response.design, settings, include_trajectory=bool(trajectory_file),
        on_feedback=(lambda state: on_state(state_to_dict(state))) if on_state else None)
    if action_result is None:
        raise RuntimeError(f"no jump result: {client.last_failure}")
    result = action_result.result
    if result.status == JumpResult.STATUS_REJECTED:
        raise Refused.of(result.message)
    if result.status == JumpResult.STATUS_FAILED:
        raise RuntimeError(f"the sim node failed to run the jump: {result.message}")
    if trajectory_file:
        write_trajectory(action_result.trajectory, trajectory_file)
    verdict = client.verdict(response.design.design_id, timeout_sec=10.0)
    report = jump_report(design_convert.design_msg_to_dict(response.design), result, verdict)
    held = verdict is not None and verdict.passed
    if args.strict:
        held = held and verdict.leg_load_ok
    return (EXIT_OK if held else EXIT_FAILED), report


# After the verdict, a recording waits this long for what the nodes send about it last (the
# verdict's /diagnostics status, the monitor's summary) [s].
RECORD_TAIL = 1.2  # [s]
# After a sweep's answer, a recording waits at most this long for every row's design, result
# and verdict to reach it [s].
RECORD_ROWS_WAIT = 30.0  # [s]


# What a sweep through the stack publishes on: its rows' designs and results (the sweep node),
# their verdicts and every node's status (the monitor).
SWEEP_PUBLISHES = ("jump/design", "jump/result", "jump/verdict", "/diagnostics")
JUMP_NODES = ("design_node", "sim_node", "monitor_node")  # what a jump goes through
SWEEP_NODES = ("monitor_node", "sweep_node")  # and a sweep through the stack
# A recording waits at most this long, before the work starts, to match the nodes'
# publishers (3 s) and hear each node's status (one a second), so that what they publish is
# in it.
RECORD_WAIT = 8.0  # [s]


def recorded_jump(client, args, on_state=None) -> tuple[int, dict]:
    """run_jump_call with everything the stack publishes meanwhile recorded (--record)."""
    from jump_stack_pkg.client import full_names
    from jump_sim_pkg.ros.record import Recorder
    with Recorder(client.node, args.record) as recorder:
        recorder.wait_ready(full_names(client.node.get_namespace(), JUMP_NODES), RECORD_WAIT)
        outcome = run_jump_call(client, args, on_state)
        time.sleep(RECORD_TAIL)
    say_recorded(recorder)
    return outcome


def say_recorded(recorder) -> None:
    print(recorder.summary(), file=sys.stderr)


def jump_here(args, namespace: str, on_state=None) -> tuple[int, dict]:
    """The jump through a client of this process: the stack it discovers, or one it starts."""
    from jump_stack_pkg.client import StackClient
    with StackClient("jumpctl_jump", namespace=namespace) as client:
        with stack_for_call(client, JUMP_NODES, client.stack_ready):
            if args.record:
                return recorded_jump(client, args, on_state)
            return run_jump_call(client, args, on_state)


def recorded_sweep(goal, points: list, args) -> list[dict]:
    """A sweep goal of the grid `points` through the stack's sweep node (each row judged
    there as the monitor judges, with the default tolerances; the stack's monitor judges them
    too, on /jump/verdict), with everything the stack publishes meanwhile recorded (--record);
    the rows done as run_sweep gives them. A Ctrl-C cancels the goal."""
    import dataclasses
    from jump_design_pkg import convert as design_convert
    from jump_stack_pkg.client import full_names
    from jump_stack_pkg.client import StackClient
    from jump_sim_pkg.ros.record import Recorder
    # signals stay this process's, so that a Ctrl-C can still cancel the goal over ROS
    with StackClient("jumpctl_sweep", namespace=namespace_of(args),
                     handle_signals=False) as client:
        with stack_for_call(client, SWEEP_NODES, client.sweep_ready):
            with Recorder(client.node, args.record) as recorder:
                recorder.wait_ready(full_names(client.node.get_namespace(), SWEEP_NODES),
                                    RECORD_WAIT, published=SWEEP_PUBLISHES)
                with progress(len(points), "sweep") as bar:
                    try:
                        answer = client.sweep(goal, on_feedback=lambda feedback: bar.update(
                            feedback.rows_done - bar.n))
                    except KeyboardInterrupt:
                        if client.last_sweep_goal is not None:
                            client.wait(client.last_sweep_goal.cancel_goal_async(), 5.0)
                        raise
                if answer is None:
                    raise RuntimeError(f"no sweep result: {client.last_failure or 'refused'}")
                if not answer.success and not answer.results:
                    raise Refused.of(answer.message)
                # every row's design, result and the monitor's verdict, which may come well
                # after the answer on a loaded machine; then the last statuses
                rows = len(answer.results)
                recorder.wait_counted({topic: rows for topic in SWEEP_PUBLISHES[:3]},
                                      RECORD_ROWS_WAIT)
                time.sleep(RECORD_TAIL)
        say_recorded(recorder)
    def index(design_id: str) -> int:  # a row's id ends in its index in the grid
        return int(design_id.rsplit("-", 1)[1])

    return [{"index": index(result.design_id),
             "point": dataclasses.asdict(points[index(result.design_id)]),
             **jump_report(design_convert.design_msg_to_dict(result.design), result, verdict)}
            for result, verdict in zip(answer.results, answer.verdicts)]
