"""jumpctl: the robot designer's command line into the jump stack.

  jumpctl design --jump-rate J --leg-length L [--mass-rate M] [--set NAME=VALUE ...]
                 [--sizing paper|strict] [--solve-foot] [--json] [--service]
  jumpctl export --jump-rate J --leg-length L [--mass-rate M] [--urdf FILE] [--mjcf FILE]
  jumpctl jump   --jump-rate J --leg-length L [--mass-rate M] [--force-scale S] [--strict]
                 [--render FILE.png|gif|mp4 [--slow-motion S]] [--record BAG]
                 [--trajectory FILE.csv] [--json] [--namespace NS]
  jumpctl sweep  --jump-rate V --leg-length V [--mass-rate V] [--workers N] [--out FILE.csv]
                 [--record BAG] [--namespace NS]
  jumpctl sweep  --figure 5|8 [--out DIR]
  jumpctl up     [--auto] [--param NODE:NAME=VALUE] [--params-file FILE.yaml] [--record BAG]
                 [--namespace NS]
  jumpctl plot   [--out DIR]

`design` and `export` answer from the design library in this process (`design --service`: from
the design node); `sweep` runs the sweep library (a local Dask cluster, or --scheduler). `jump`
talks to the running stack over ROS 2; where none answers within a few seconds it starts the
nodes it needs for the one call. Exit status: 0 success (jump: the verdict passed), 1 the
verdict failed, 2 the input was refused.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import subprocess
import sys
import time
from typing import Optional

# Only what a call answered by jumpctl's daemon needs, at the top: the design library (numpy)
# and rclpy are imported where they are used, as such a call needs neither and their imports
# were most of its time (bench/bench_jump_cli.py).
from jump_design_pkg import quantities
from jump_design_pkg.quantities import LANDING_MODES, OPTIONAL_CONSTANTS, SIZINGS, UNITS
from jump_msgs_defs.msg import JumpResult, JumpState, SimSettings
from jump_msgs_defs.srv import ComputeDesign

EXIT_OK, EXIT_FAILED, EXIT_REFUSED = 0, 1, 2
DISCOVERY_WAIT = 1.0  # how long a running stack has to answer before one is started [s]
START_WAIT = 20.0  # how long a started node may take to come up [s]

_CONSTANT_FIELDS = {q.key: q.field for q in quantities.CONSTANTS}  # JSON key -> msg field

# Rows of the design table: (key, label)
DESIGN_ROWS = [(q.key, q.label) for q in quantities.DESIGN]


class Refused(Exception):
    """The input was refused; the message says which field and why (exit status 2)."""


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def design_request(args) -> ComputeDesign.Request:
    """A ComputeDesign request from the command line; Refused names a bad --set."""
    request = ComputeDesign.Request(jump_rate=args.jump_rate or 0.0, leg_length=args.leg_length,
                                    mass_rate=args.mass_rate or 0.0,
                                    force_mass_rate=getattr(args, "force_mass_rate", 0.0) or 0.0,
                                    sizing=SIZINGS.index(getattr(args, "sizing", "paper")),
                                    solve_foot=bool(getattr(args, "solve_foot", False)))
    for item in getattr(args, "set", None) or []:
        name, eq, text = item.partition("=")
        if not eq or name not in _CONSTANT_FIELDS:
            raise Refused(f"--set {item!r}: expected NAME=VALUE with NAME one of "
                          f"{' '.join(_CONSTANT_FIELDS)}")
        try:
            value = float(text)
        except ValueError:
            raise Refused(f"--set {name}: not a number: {text!r}") from None
        if value == 0.0 and _CONSTANT_FIELDS[name] in OPTIONAL_CONSTANTS:
            raise Refused(f"--set {name}: 0 cannot be asked for: a request's 0 takes the "
                          f"design node's own {name} (none unless its parameter sets one), "
                          f"so leave --set {name} out")
        if value == 0.0 or not math.isfinite(value):
            raise Refused(f"--set {name}: must be a finite non-zero number, got {text!r}")
        setattr(request.constants, _CONSTANT_FIELDS[name], value)
    return request


def _format_table(rows: list[tuple[str, str, str]]) -> str:
    width = [max(len(row[i]) for row in rows) for i in range(3)]
    return "\n".join(f"{a:<{width[0]}}  {b:>{width[1]}}  {c}" for a, b, c in rows)


def design_table(design: dict) -> str:
    """A readable table of a design dict (the JSON keys) with units."""
    rows = [(label, f"{design[key]:.6g}", UNITS[key]) for key, label in DESIGN_ROWS]
    rows.append(("m^ chosen by the service", str(design["mass_rate_optimal"]).lower(), ""))
    rows.append(("leg sizing", design["sizing"], ""))
    rows.append(("limits broken", ", ".join(design["limits_broken"]) or "none", ""))
    rows += [(f"constant {key}", f"{design[key]:.6g}", UNITS[key]) for key in _CONSTANT_FIELDS]
    return _format_table(rows)


@contextlib.contextmanager
def stack_for_call(client, nodes: tuple[str, ...], ready, params: Optional[dict] = None):
    """Yield with `nodes` serving: a running stack where one answers, else one for this call.

    A stack whose nodes are in the ROS graph but not yet all discovered is waited for, not
    duplicated: two design services or sim nodes in one domain would answer the same call (two
    monitors, two verdicts per jump). Discovery of a running node can take 3 s here, so the
    graph is watched for as long as `jumpctl up` looks (stack.probe_seconds()) before a stack
    is started for this call.
    """
    from jump_design_pkg.client import poll_until
    from jump_sim_pkg.stack import probe_seconds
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
    from jump_sim_pkg.stack import Stack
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
        raise Refused(response.message)
    return response


def _namespace(args) -> str:
    """The stack's namespace from --namespace, checked; Refused says why a name is none."""
    from jump_design_pkg.client import full_namespace
    try:
        return full_namespace(args.namespace)
    except ValueError as error:
        raise Refused(f"--namespace: {error}") from None


def cmd_design(args) -> int:
    from jump_design_pkg import convert as design_convert
    request = design_request(args)
    if args.service:
        from jump_design_pkg.client import DesignClient
        with DesignClient("jumpctl_design", namespace=_namespace(args)) as client:
            with stack_for_call(client, ("design_node",), client.wait_for_service):
                response = call_design(client, request)
        design = design_convert.design_msg_to_dict(response.design)
    else:  # the design library in this process: the answer the service gives with Table II
        from jump_design_pkg import model
        try:
            answer, objective = design_convert.answer_request(request, model.Constants())
        except model.DesignError as error:
            raise Refused(str(error)) from None
        design = quantities.design_report(answer, objective, design_convert.new_design_id())
    print(json.dumps(design, indent=2) if args.json else design_table(design))
    return EXIT_OK


def cmd_export(args) -> int:
    """The designed robot as URDF and/or MJCF files in SI units (the design library, in this
    process, as `design` answers it)."""
    from jump_design_pkg import convert as design_convert
    if args.urdf is None and args.mjcf is None:
        raise Refused("export: give --urdf FILE, --mjcf FILE or both")
    _check_out_file(args.urdf, ".urdf", "--urdf")
    _check_out_file(args.mjcf, ".xml", "--mjcf")
    from jump_design_pkg import model
    try:
        design, _ = design_convert.answer_request(design_request(args), model.Constants())
    except model.DesignError as error:
        raise Refused(str(error)) from None
    from jump_sim_pkg import export
    from jump_sim_pkg.robot import RobotSpec
    robot = RobotSpec.of_design(design)
    try:
        texts = {args.urdf: export.urdf(robot) if args.urdf else "",
                 args.mjcf: export.mjcf(robot) if args.mjcf else ""}
    except ValueError as error:  # a robot the sim cannot build (RobotSpec.check, timestep)
        raise Refused(f"export: {error}") from None
    for path, text in texts.items():
        if path:
            with open(path, "w", encoding="utf-8") as out:
                out.write(text)
            print(path)
    return EXIT_OK


def _verdict_dict(verdict) -> dict:
    """A JumpVerdict's fields as the JSON object's "verdict" (None: no verdict came)."""
    if verdict is None:
        return {"passed": False, "missing": True, "reason": "no verdict from the monitor"}
    return {field: getattr(verdict, field) for field in verdict.get_fields_and_field_types()
            if field not in ("header", "design_id")}


def jump_report(design: dict, result: JumpResult, verdict) -> dict:
    """The JSON object of `jumpctl jump`: design, sim and verdict."""
    from jump_sim_pkg.convert import result_to_dict
    return {"design": design, "sim": result_to_dict(result), "verdict": _verdict_dict(verdict)}


def jump_table(report: dict) -> str:
    d, s, v = report["design"], report["sim"], report["verdict"]
    rows = [("", "predicted", "measured")]

    def row(label, predicted, measured, unit):
        rows.append((f"{label} [{unit}]", f"{predicted:.6g}" if predicted is not None else "",
                     f"{measured:.6g}" if measured is not None else ""))

    row("h_max", d["h_max"], s["h_max"], "m")
    row("jump rate J", d["J_hat"], s["jump_rate"], "-")
    row("lift-off speed", d["v_jum"], s["v_liftoff"], "m/s")
    row("stroke-end speed", d["v_acc"], s["v_stroke_end"], "m/s")
    row("e_los", d["e_los"], s["e_los"], "-")
    row("leg load, stroke", d["P_buc"], s["peak_leg_load_stroke"], "N")
    row("leg load, landing", d["P_buc"], s["peak_leg_load_landing"], "N")
    row("lift-off time", None, s["t_liftoff"], "s")
    row("apex time", None, s["t_apex"], "s")
    text = (f"l = {d['l']:g} m, M = {d['M']:.6g} kg, d = {d['d']:.6g} m, F = {d['F']:.6g} N, "
            f"F^ = {d['F_hat']:.6g}, m^ = {d['m_hat']:.6g}; design {d['design_id']}\n")
    text += _format_table(rows)
    text += (f"\n(leg-load rows: predicted column is the buckling load P_buc)\n"
             f"sim: {s['message']}; {s['steps']} steps of {s['settings']['timestep']:.3g} s, "
             f"landing {s['settings']['landing_mode']}, force_scale {s['settings']['force_scale']:g}, "
             f"contact/stop stiffness {s['settings']['contact_stiffness']:.4g} N/m, "
             f"MuJoCo {s['mujoco_version']}\n")
    text += f"verdict: {v['reason']}"
    return text


def write_trajectory(trajectory, path: str) -> None:
    """A JumpTrajectory as CSV: a column per array (time, phase, then JumpState's fields,
    SI units), a row per state sample."""
    import csv
    columns = [name for name, kind in trajectory.get_fields_and_field_types().items()
               if kind.startswith("sequence")]
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(columns)
        writer.writerows(zip(*(getattr(trajectory, name) for name in columns)))
    print(f"wrote {len(trajectory.time)} state samples to {path}", file=sys.stderr)


class LiveLine:
    """A jump's action feedback (convert.state_to_dict's dicts) on stderr while it runs: on a
    terminal one line, rewritten in place, that stays as the run's last state; elsewhere (a
    log, a pipe) a line at each phase change. A stderr that has gone (a closed pipe) is
    passed over: the jump goes on."""

    def __init__(self, out=None) -> None:
        self._out = out if out is not None else sys.stderr
        self._tty = self._out.isatty()
        # from the message's constants: the core's Phase would cost this call its imports
        self._names = {getattr(JumpState, name): name.removeprefix("PHASE_").lower()
                       for name in dir(JumpState) if name.startswith("PHASE_")}
        self._last = {JumpState.PHASE_SETTLED, JumpState.PHASE_ENDED}  # a run's last event
        self._start: Optional[float] = None  # [s] sim time of the first state heard
        self._phase: Optional[int] = None
        self._open = False  # the terminal line has no line end yet

    def __call__(self, state: dict) -> None:
        if self._start is None:
            self._start = state["time"]
        phase = state["phase"]
        text = (f"jump {state['design_id'][:8]}: {self._names.get(phase, str(phase)):<9} "
                f"t {state['time'] - self._start:6.3f} s  body {state['body_height']:7.4f} m "
                f"{state['body_velocity']:+7.3f} m/s  ground {state['ground_force']:9.4g} N")
        with contextlib.suppress(OSError):
            if self._tty:
                self._out.write("\r\x1b[K" + text)  # back to the line's start, the rest erased
                self._open = True
            elif phase != self._phase:
                self._out.write(text + "\n")
            self._phase = phase
            if phase in self._last:  # what the call says next goes on a line of its own
                self.close()
            self._out.flush()

    def close(self) -> None:
        if self._open:
            self._open = False
            with contextlib.suppress(OSError):
                self._out.write("\n")
                self._out.flush()


def run_jump_call(client, args, on_state=None) -> tuple[int, dict]:
    """Design, simulate and judge one jump through a ready stack; (exit status, report).
    on_state(state dict), if given, gets the action's feedback as the jump runs."""
    from jump_design_pkg import convert as design_convert
    response = call_design(client, design_request(args))
    from jump_sim_pkg.report import LANDING_NAMES
    landing = (SimSettings.LANDING_DEFAULT if args.landing is None
               else int(LANDING_NAMES[args.landing]))
    settings = SimSettings(force_scale=args.force_scale or 0.0, landing_mode=landing)
    trajectory_file = getattr(args, "trajectory", None)
    from jump_sim_pkg.convert import state_to_dict
    action_result = client.simulate(
        response.design, settings, include_trajectory=bool(trajectory_file),
        on_feedback=(lambda state: on_state(state_to_dict(state))) if on_state else None)
    if action_result is None:
        raise RuntimeError(f"no jump result: {client.last_failure}")
    result = action_result.result
    if result.status == JumpResult.STATUS_REJECTED:
        raise Refused(result.message)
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


# What a sweep through the stack publishes on: its rows' designs and results (the sweep node),
# their verdicts and every node's status (the monitor).
SWEEP_PUBLISHES = ("jump/design", "jump/result", "jump/verdict", "/diagnostics")
JUMP_NODES = ("design_node", "sim_node", "monitor_node")  # what a jump goes through
SWEEP_NODES = ("monitor_node", "sweep_node")  # and a sweep through the stack
# A recording waits at most this long, before the work starts, to match the nodes'
# publishers (3 s) and hear each node's status (one a second), so that what they publish is
# in it.
RECORD_WAIT = 8.0  # [s]


def _recorded(client, args, on_state=None) -> tuple[int, dict]:
    """run_jump_call with everything the stack publishes meanwhile recorded (--record)."""
    from jump_design_pkg.client import full_names
    from jump_sim_pkg.record import Recorder
    with Recorder(client.node, args.record) as recorder:
        recorder.wait_ready(full_names(client.node.get_namespace(), JUMP_NODES), RECORD_WAIT)
        outcome = run_jump_call(client, args, on_state)
        time.sleep(RECORD_TAIL)
    _say_recorded(recorder)
    return outcome


def _say_recorded(recorder) -> None:
    print(recorder.summary(), file=sys.stderr)


def _jump_here(args, namespace: str, on_state=None) -> tuple[int, dict]:
    """The jump through a client of this process: the stack it discovers, or one it starts."""
    from jump_sim_pkg.client import StackClient
    with StackClient("jumpctl_jump", namespace=namespace) as client:
        with stack_for_call(client, JUMP_NODES, client.stack_ready):
            if args.record:
                return _recorded(client, args, on_state)
            return run_jump_call(client, args, on_state)


def cmd_jump(args) -> int:
    if args.force_scale is not None and not (math.isfinite(args.force_scale)
                                             and args.force_scale > 0.0):
        raise Refused(f"--force-scale: must be a finite number > 0, got {args.force_scale!r}")
    if args.render is not None:
        from jump_sim_pkg.render import MAX_SLOW_MOTION, MIN_SLOW_MOTION, SUFFIXES
        _check_out_file(args.render, SUFFIXES, "--render")
        if not (math.isfinite(args.slow_motion)
                and MIN_SLOW_MOTION <= args.slow_motion <= MAX_SLOW_MOTION):
            raise Refused(f"--slow-motion: {MIN_SLOW_MOTION:g} to {MAX_SLOW_MOTION:g}, got "
                          f"{args.slow_motion!r}")
    _check_out_file(args.trajectory, ".csv", "--trajectory")
    _check_record(args.record)
    answer = None
    line = LiveLine()
    try:
        # --record and --trajectory need a client of this process; JUMPCTL_NO_DAEMON=1 asks
        # for one
        if not (args.record or args.trajectory or os.environ.get("JUMPCTL_NO_DAEMON") == "1"):
            from jump_sim_pkg import daemon
            portable = {key: value for key, value in vars(args).items() if key != "func"}
            # a name that is no namespace has no daemon, and is refused below
            answer = daemon.call(args.namespace, {"command": "jump", "args": portable},
                                 on_feedback=line)
        if answer is not None:  # `jumpctl up`'s daemon ran it
            if "refused" in answer:
                raise Refused(answer["refused"])
            if "error" in answer:
                raise RuntimeError(answer["error"])
            status, report = answer["exit"], answer["report"]
        else:
            status, report = _jump_here(args, _namespace(args), line)
    finally:
        line.close()
    print(json.dumps(report, indent=2) if args.json else jump_table(report))
    if args.render and report["sim"]["status"] != JumpResult.STATUS_OK:
        print(f"jumpctl: nothing rendered: the jump did not complete "
              f"({report['sim']['message']})", file=sys.stderr)
    elif args.render:
        from jump_sim_pkg.render import VideoTooLong, render_jump
        try:
            render_jump(report, args.render, args.slow_motion)
            print(f"rendered {args.render}", file=sys.stderr)
        except VideoTooLong as error:  # known only once the run's duration is: the jump
            print(f"jumpctl: nothing rendered: {error}", file=sys.stderr)  # stands, and its exit
    return status


def _grid_arg(option: str, text: Optional[str]) -> list[float]:
    from jump_sim_pkg.sweep import grid_values
    if text is None:
        return []
    try:
        return grid_values(text)
    except ValueError as error:
        raise Refused(f"{option}: {error}") from None


def _finite_or_none(value):
    """JSON has no NaN or infinity: a figure that does not exist (a refused design's) is null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: _finite_or_none(item) for key, item in value.items()}
    return value


def _progress(total: int, label: str):
    from tqdm import tqdm
    return tqdm(total=total, desc=label, unit="design", file=sys.stderr, mininterval=0.5,
                dynamic_ncols=True)


def _check_record(path: Optional[str]) -> None:
    """Refuse a --record bag that cannot be written, before any work is done."""
    if path is None:
        return  # and the stack module, which imports rclpy, is left out
    from jump_sim_pkg.stack import check_record
    try:
        check_record(path)
    except ValueError as error:
        raise Refused(str(error)) from None


def _check_out_file(path: Optional[str], suffix, option: str = "--out") -> None:
    """Refuse an output file that cannot be written, or whose name does not end in `suffix`
    (or one of a tuple of them), before any work is done."""
    import os
    import pathlib
    if path is None:
        return
    target = pathlib.Path(path)
    if not path or target.is_dir():
        raise Refused(f"{option} {path!r}: must name a file, not a folder")
    suffixes = (suffix,) if isinstance(suffix, str) else tuple(suffix)
    if target.suffix.lower() not in suffixes:
        raise Refused(f"{option} {path!r}: must end in {' or '.join(suffixes)}")
    folder = target.parent
    if not folder.is_dir():
        raise Refused(f"{option} {path!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise Refused(f"{option} {path!r}: folder {str(folder)!r} is not writable")


def _check_out_folder(path: str, option: str = "--out") -> None:
    """Refuse an output folder that cannot be made or written, before any work is done."""
    import os
    import pathlib
    if not path:
        raise Refused(f"{option}: must name a folder")
    folder = pathlib.Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise Refused(f"{option} {path!r}: cannot make that folder: {error.strerror}") from None
    if not os.access(folder, os.W_OK):
        raise Refused(f"{option} {path!r}: folder is not writable")


def cmd_sweep(args) -> int:
    from jump_design_pkg import convert as design_convert
    import csv
    import os
    import pathlib
    from jump_sim_pkg import sweep
    scheduler = args.scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    if args.workers is not None and not 1 <= args.workers <= sweep.MAX_WORKERS:
        raise Refused(f"--workers: must be 1 to {sweep.MAX_WORKERS}, got {args.workers}")
    if args.figure is not None:
        if args.record:
            raise Refused("--record: records a sweep of a grid, not --figure")
        return _sweep_figure(args, scheduler)
    _check_out_file(args.out, ".jsonl" if args.json else ".csv")
    _check_record(args.record)
    request = design_request(argparse.Namespace(jump_rate=None, leg_length=1.0, mass_rate=None,
                                                set=args.set))
    from jump_design_pkg import model
    constants = design_convert.constants_from_msg(request.constants, model.Constants())
    if args.leg_length is None:
        raise Refused("--leg-length: required")
    grid = sweep.Grid(leg_length=_grid_arg("--leg-length", args.leg_length),
                      jump_rate=_grid_arg("--jump-rate", args.jump_rate),
                      force_mass_rate=_grid_arg("--force-mass-rate", args.force_mass_rate),
                      mass_rate=_grid_arg("--mass-rate", args.mass_rate) or [0.0],
                      force_scale=_grid_arg("--force-scale", args.force_scale) or [1.0])
    from jump_sim_pkg.report import LANDING_NAMES
    config = sweep.DEFAULT_CONFIG
    if args.landing is not None:
        import dataclasses
        config = dataclasses.replace(config, landing=LANDING_NAMES[args.landing])
    settings = sweep.SweepSettings(constants=constants, config=config, sizing=args.sizing)
    try:
        points = grid.points()
        settings.check()
    except sweep.GridError as error:
        raise Refused(str(error)) from None
    workers = args.workers
    if workers is None and scheduler is None and len(points) <= sweep.IN_PROCESS_ROWS:
        workers = 1  # a cluster costs more to start than a handful of jumps take
    start = time.perf_counter()
    if args.record:
        from jump_msgs_defs.action import SimulateSweep
        goal = SimulateSweep.Goal(
            leg_length=grid.leg_length, jump_rate=grid.jump_rate,
            force_mass_rate=grid.force_mass_rate, mass_rate=grid.mass_rate,
            force_scale=grid.force_scale, constants=request.constants,
            sizing=SIZINGS.index(args.sizing), workers=workers or 0, scheduler=scheduler or "",
            settings=SimSettings(landing_mode=int(config.landing) if args.landing else 0))
        rows = _recorded_sweep(goal, points, args)
    else:
        with _progress(len(points), "sweep") as bar:
            rows = _on_cluster(lambda: sweep.run_sweep(points, settings, workers=workers,
                                                       scheduler=scheduler,
                                                       on_row=lambda row: bar.update(1)),
                               scheduler)
    wall = time.perf_counter() - start
    out = open(args.out, "w", newline="") if args.out else sys.stdout
    try:
        if args.json:
            for row in rows:
                print(json.dumps(_finite_or_none({key: row[key] for key in
                                                  ("design", "sim", "verdict")})), file=out)
        else:
            writer = csv.writer(out)
            writer.writerow(sweep.header())
            writer.writerows(sweep.table_row(row) for row in rows)
    finally:
        if out is not sys.stdout:
            out.close()
    print(_summary_line(sweep.summary(rows, wall), args.out), file=sys.stderr)
    return EXIT_OK if all(row["verdict"]["passed"] for row in rows) else EXIT_FAILED


def _recorded_sweep(goal, points: list, args) -> list[dict]:
    """A sweep goal of the grid `points` through the stack's sweep node (each row judged
    there as the monitor judges, with the default tolerances; the stack's monitor judges them
    too, on /jump/verdict), with everything the stack publishes meanwhile recorded (--record);
    the rows done as run_sweep gives them. A Ctrl-C cancels the goal."""
    import dataclasses
    from jump_design_pkg import convert as design_convert
    from jump_design_pkg.client import full_names
    from jump_sim_pkg.client import StackClient
    from jump_sim_pkg.record import Recorder
    # signals stay this process's, so that a Ctrl-C can still cancel the goal over ROS
    with StackClient("jumpctl_sweep", namespace=_namespace(args),
                     handle_signals=False) as client:
        with stack_for_call(client, SWEEP_NODES, client.sweep_ready):
            with Recorder(client.node, args.record) as recorder:
                recorder.wait_ready(full_names(client.node.get_namespace(), SWEEP_NODES),
                                    RECORD_WAIT, published=SWEEP_PUBLISHES)
                with _progress(len(points), "sweep") as bar:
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
                    raise Refused(answer.message)
                time.sleep(RECORD_TAIL)
        _say_recorded(recorder)
    def point(design_id: str) -> dict:  # a row's id ends in its index in the grid
        return dataclasses.asdict(points[int(design_id.rsplit("-", 1)[1])])

    return [{"point": point(result.design_id),
             **jump_report(design_convert.design_msg_to_dict(result.design), result, verdict)}
            for result, verdict in zip(answer.results, answer.verdicts)]


def _percent(fraction: float) -> str:
    return f"{100 * fraction:.4f} %" if math.isfinite(fraction) else "none (no jump measured)"


def _on_cluster(work, scheduler: Optional[str]):
    """work(), with a scheduler that cannot be reached or parsed reported in one line."""
    from jump_sim_pkg.sweep import GridError
    try:
        return work()
    except GridError as error:
        raise Refused(str(error)) from None
    except ValueError as error:  # a malformed address
        raise Refused(f"--scheduler {scheduler!r}: {error}") from None
    except (OSError, TimeoutError) as error:
        raise RuntimeError(f"the Dask scheduler {scheduler!r} cannot be reached: "
                           f"{type(error).__name__}: {error}") from None


def _summary_line(summary: dict, out: Optional[str]) -> str:
    margin = summary["worst_landing_margin"]
    landing = (f"worst landing margin {margin:.4g}" if math.isfinite(margin)
               else "no landing loads")
    return (f"sweep: {summary['rows']} rows, {summary['passed']} passed, {summary['failed']} "
            f"failed; worst |h_max error| {_percent(summary['worst_abs_h_max_rel_error'])}, "
            f"{landing}; "
            f"{summary['wall_time']:.2f} s" + (f"; table in {out}" if out else ""))


def _sweep_figure(args, scheduler: Optional[str]) -> int:
    import pathlib
    from jump_sim_pkg import sweep, sweep_figures
    from jump_sim_pkg.jump import Status
    if args.figure not in sweep_figures.FIGURES:
        raise Refused(f"--figure: one of {sorted(sweep_figures.FIGURES)}, got {args.figure}")
    out_dir = pathlib.Path(args.out or "out/plots")
    _check_out_folder(str(out_dir))
    total = len(sweep_figures.FIGURES[args.figure][1]())
    start = time.perf_counter()
    with _progress(total, f"Fig. {args.figure}") as bar:
        path, rows = _on_cluster(lambda: sweep_figures.write_figure(
            args.figure, out_dir, args.workers, scheduler, on_row=lambda row: bar.update(1)),
            scheduler)
    print(_summary_line(sweep.summary(rows, time.perf_counter() - start), None),
          file=sys.stderr)
    print(path)
    # The prediction held where the row passed, and where the equations say the robot cannot
    # jump (J <= 0) and MuJoCo kept it on the ground.
    held = all(row["verdict"]["passed"] or (row["sim"]["status"] == Status.NO_JUMP
                                            and row["design"].get("J_hat", 1.0) <= 0.0)
               for row in rows)
    return EXIT_OK if held else EXIT_FAILED


def cmd_up(args) -> int:
    from jump_sim_pkg.stack import run_foreground, stack_params
    _check_record(args.record)
    try:
        params = stack_params(args.param, args.params_file)
    except ValueError as error:
        raise Refused(str(error)) from None
    return run_foreground(args.auto, params, _namespace(args), args.record)


def cmd_plot(args) -> int:
    _check_out_folder(args.out)
    from jump_design_pkg.plots import write_all
    for path in write_all(args.out):
        print(path)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="jumpctl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    def design_args(p):
        p.add_argument("--jump-rate", type=_number, help="J^ = h_max / l_acc to reach [-]")
        p.add_argument("--leg-length", type=_number, required=True, help="leg length l [m]")
        p.add_argument("--mass-rate", type=_number, default=0.0,
                       help="m^ = m_b / m_l [-]; omitted or 0: the optimum")
        p.add_argument("--force-mass-rate", type=_number, default=0.0,
                       help="instead of --jump-rate: the F^ the actuator has [-]")
        p.add_argument("--set", action="append", metavar="NAME=VALUE",
                       help="a design constant for this request: "
                            + " ".join(_CONSTANT_FIELDS))
        p.add_argument("--sizing", choices=SIZINGS, default="paper",
                       help="leg diameter: paper, eq. (13) (default), or strict: the smallest "
                            "that carries k_saf times the design, stroke and landing loads")
        p.add_argument("--solve-foot", action="store_true",
                       help="give the robot the stiffest foot (k_foot) that keeps its braked "
                            "landing load within P_buc / k_saf (0: it needs none)")
        p.add_argument("--json", action="store_true", help="one JSON object, SI units")

    def namespace_arg(p) -> None:
        p.add_argument("--namespace", default="", metavar="NS",
                       help="the stack's namespace (jumpctl up --namespace NS), where its "
                            "relative names resolve: NS/jump/simulate, ...; default the root")

    p = sub.add_parser("design", help="design a robot (the design library, in this process)")
    design_args(p)
    p.add_argument("--service", action="store_true",
                   help="ask the design node instead (its parameters are the defaults of "
                        "the constants; one is started for the call if none runs)")
    namespace_arg(p)
    p.set_defaults(func=cmd_design)

    p = sub.add_parser("export", help="the designed robot as URDF and MJCF files, SI units")
    design_args(p)
    p.add_argument("--urdf", metavar="FILE.urdf", help="write the robot's URDF here")
    p.add_argument("--mjcf", metavar="FILE.xml", help="write the sim's MuJoCo model here")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("jump", help="design, simulate and judge one jump")
    design_args(p)
    p.add_argument("--force-scale", type=_number, default=None,
                   help="the actuator delivers force_scale * F [-] (default: the node's, 1)")
    p.add_argument("--landing", choices=LANDING_MODES, default=None,
                   help="landing model (default: the sim node's parameter, brake)")
    p.add_argument("--render", metavar="FILE.png|gif|mp4",
                   help="also film the jump: a filmstrip and a height plot (.png) or a video "
                        "(.gif, .mp4, 30 frames a second)")
    p.add_argument("--slow-motion", type=_number, default=1.0, metavar="S",
                   help="a video plays S times slower than real time (default 1)")
    p.add_argument("--trajectory", metavar="FILE.csv",
                   help="write every state sample of the run (the sim node's sample_rate, "
                        "1 kHz of sim time by default) as CSV, SI units")
    p.add_argument("--strict", action="store_true",
                   help="exit 0 only when the prediction held and the leg holds too")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="record everything the stack publishes for this jump into a new "
                        "rosbag2 bag folder BAG (MCAP storage, BAG/BAG.mcap)")
    namespace_arg(p)
    p.set_defaults(func=cmd_jump)

    p = sub.add_parser(
        "sweep", help="design, simulate and judge a grid of designs (CSV or JSON lines)",
        description="Each of --jump-rate, --force-mass-rate, --leg-length, --mass-rate and "
                    "--force-scale takes a number, a comma list (0.4,2) or a range "
                    "START:STOP:COUNT[:lin|:log] (lin by default); the grid is their product. "
                    "Runs on a local Dask cluster (one worker per core), on --scheduler ADDR "
                    "(or $DASK_SCHEDULER_ADDRESS), or in this process with --workers 1. "
                    "Exit 0 when every row passed, 1 when any failed, 2 when refused.")
    p.add_argument("--jump-rate", metavar="V", help="J^ values [-]")
    p.add_argument("--force-mass-rate", metavar="V", help="instead of --jump-rate: F^ values [-]")
    p.add_argument("--leg-length", metavar="V", help="l values [m]")
    p.add_argument("--mass-rate", metavar="V", help="m^ values [-]; 0 or omitted: the optimum")
    p.add_argument("--force-scale", metavar="V", help="force_scale values [-] (default 1)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a design constant for every row: " + " ".join(_CONSTANT_FIELDS))
    p.add_argument("--landing", choices=LANDING_MODES, default=None,
                   help="landing model (default brake)")
    p.add_argument("--sizing", choices=SIZINGS, default="paper",
                   help="every row's leg: paper, eq. (13) (default), or strict")
    p.add_argument("--workers", type=int, default=None,
                   help="local Dask workers (default: one per core); 1 = in this process")
    p.add_argument("--scheduler", metavar="ADDR", default=None,
                   help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--out", metavar="FILE.csv",
                   help="write the table here, FILE.csv (with --json: FILE.jsonl; with "
                        "--figure: the folder of the PNG)")
    p.add_argument("--json", action="store_true",
                   help="one JSON object per row, as `jumpctl jump --json` prints")
    p.add_argument("--figure", type=int, choices=[5, 8], default=None,
                   help="the paper's Fig. 5 or Fig. 8 by simulation (PNG into --out DIR)")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="run the grid through the stack's sweep node (the stack's monitor "
                        "judges each row too, on /jump/verdict) and record everything the "
                        "stack publishes meanwhile into a new rosbag2 bag folder BAG (MCAP "
                        "storage)")
    namespace_arg(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("up", help="run the whole stack in the foreground until Ctrl-C")
    p.add_argument("--auto", action="store_true", help="simulate every design answered")
    p.add_argument("--param", action="append", default=[], metavar="NODE:NAME=VALUE")
    p.add_argument("--params-file", metavar="FILE.yaml",
                   help="ROS 2 parameters YAML (node names or /** with ros__parameters), as "
                        "the launch file's params_file takes; --param items override it")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="record everything the stack publishes, until it stops, into a new "
                        "rosbag2 bag folder BAG (MCAP storage, BAG/BAG.mcap)")
    namespace_arg(p)
    p.set_defaults(func=cmd_up)

    p = sub.add_parser("plot", help="PNGs of the paper's figures 4, 6, 7 and 8")
    p.add_argument("--out", default="out/plots", help="output folder")
    p.set_defaults(func=cmd_plot)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except Refused as error:
        print(f"jumpctl: refused: {error}", file=sys.stderr)
        return EXIT_REFUSED
    except RuntimeError as error:
        print(f"jumpctl: {error}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which closed early
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
