"""jumpctl's commands, one function each: design, export, jump, sweep, up and plot. Each
returns its exit status; a refusal (Refused) and a fault (RuntimeError) go up to main()."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import time
from typing import Optional

from jump_design_pkg.errors import Refused
from jump_design_pkg.quantities import SIZINGS
from jump_msgs_defs.msg import JumpResult, SimSettings
from jump_sim_pkg.cli.calls import (EXIT_FAILED, EXIT_OK, RENDER_NOT_EXTERNAL, call_design,
                                    design_request, jump_here, recorded_sweep, stack_for_call)
from jump_sim_pkg.cli.checks import (check_out_file, check_out_folder, check_record, grid_arg,
                                     namespace_of)
from jump_sim_pkg.cli.output import (LiveLine, design_table, jump_table,
                                     progress, summary_line)
from jump_sim_pkg.core.outcome import LANDING_NAMES


def cmd_design(args) -> int:
    from jump_design_pkg import convert as design_convert
    request = design_request(args)
    if args.service:
        from jump_stack_pkg.client import DesignClient
        with DesignClient("jumpctl_design", namespace=namespace_of(args)) as client:
            with stack_for_call(client, ("design_node",), client.wait_for_service):
                response = call_design(client, request)
        design = design_convert.design_msg_to_dict(response.design)
    else:  # the design library in this process: the answer the service gives with Table II
        from jump_design_pkg import model
        answer, objective = design_convert.answer_request(request, model.Constants())
        design = model.design_report(answer, objective, design_convert.new_design_id(),
                                     design_convert.drive_request(request, answer))
    print(json.dumps(design, indent=2) if args.json else design_table(design))
    return EXIT_OK


def cmd_export(args) -> int:
    """The designed robot as URDF and/or MJCF files in SI units (the design library, in this
    process, as `design` answers it)."""
    from jump_design_pkg import convert as design_convert
    if args.urdf is None and args.mjcf is None:
        raise Refused.of("export: give --urdf FILE, --mjcf FILE or both")
    check_out_file(args.urdf, ".urdf", "--urdf")
    check_out_file(args.mjcf, ".xml", "--mjcf")
    from jump_design_pkg import model
    request = design_request(args)
    design, _ = design_convert.answer_request(request, model.Constants())
    drive = design_convert.drive_request(request, design)
    from jump_sim_pkg.core import export
    from jump_sim_pkg.core.robot import RobotSpec
    robot = RobotSpec.of_design(design)
    if drive is not None:  # the motor's actuator (ctrl 1: full voltage) and rotor
        robot = robot.driven_by(drive.motor, drive.ratio)
    try:
        texts = {args.urdf: export.urdf(robot) if args.urdf else "",
                 args.mjcf: export.mjcf(robot) if args.mjcf else ""}
    except ValueError as error:  # a robot the sim cannot build (RobotSpec.check, timestep)
        raise Refused.of(f"export: {error}") from None
    for path, text in texts.items():
        if path:
            with open(path, "w", encoding="utf-8") as out:
                out.write(text)
            print(path)
    return EXIT_OK


def cmd_jump(args) -> int:
    if args.force_scale is not None and not (math.isfinite(args.force_scale)
                                             and args.force_scale > 0.0):
        raise Refused.of(f"--force-scale: must be a finite number > 0, got {args.force_scale!r}")
    if args.render is not None:
        from jump_sim_pkg.core.render import MAX_SLOW_MOTION, MIN_SLOW_MOTION, SUFFIXES
        if args.control == "external":
            raise Refused.of(f"--render: {RENDER_NOT_EXTERNAL}")
        check_out_file(args.render, SUFFIXES, "--render")
        if not (math.isfinite(args.slow_motion)
                and MIN_SLOW_MOTION <= args.slow_motion <= MAX_SLOW_MOTION):
            raise Refused.of(f"--slow-motion: {MIN_SLOW_MOTION:g} to {MAX_SLOW_MOTION:g}, got "
                          f"{args.slow_motion!r}")
    check_out_file(args.trajectory, ".csv", "--trajectory")
    check_record(args.record)
    answer = None
    line = LiveLine()
    try:
        # --record and --trajectory need a client of this process; JUMPCTL_NO_DAEMON=1 asks
        # for one
        if not (args.record or args.trajectory or os.environ.get("JUMPCTL_NO_DAEMON") == "1"):
            from jump_sim_pkg.cli import daemon
            portable = {key: value for key, value in vars(args).items() if key != "func"}
            if args.motor is not None and os.path.isfile(args.motor):  # the daemon's cwd
                portable["motor"] = os.path.abspath(args.motor)
            # a name that is no namespace has no daemon, and is refused below
            try:
                answer = daemon.call(args.namespace, {"command": "jump", "args": portable},
                                     on_feedback=line)
            except daemon.DaemonSilent as error:
                print(f"jumpctl: {error}; finding the stack without it", file=sys.stderr)
        if answer is not None:  # `jumpctl up`'s daemon ran it
            if "refused" in answer:
                raise Refused.of(answer["refused"])
            if "error" in answer:
                raise RuntimeError(answer["error"])
            status, report = answer["exit"], answer["report"]
        else:
            status, report = jump_here(args, namespace_of(args), line)
    finally:
        line.close()
    print(json.dumps(report, indent=2) if args.json else jump_table(report))
    if args.render and report["sim"]["status"] != JumpResult.STATUS_OK:
        print(f"jumpctl: nothing rendered: the jump did not complete "
              f"({report['sim']['message']})", file=sys.stderr)
    elif args.render:
        from jump_sim_pkg.core.render import VideoTooLong, render_jump
        try:
            render_jump(report, args.render, args.slow_motion)
            print(f"rendered {args.render}", file=sys.stderr)
        except VideoTooLong as error:  # known only once the run's duration is: the jump
            print(f"jumpctl: nothing rendered: {error}", file=sys.stderr)  # stands, and its exit
    return status


def cmd_sweep(args) -> int:
    from jump_sim_pkg.core import sweep
    scheduler = args.scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    if args.workers is not None and not 1 <= args.workers <= sweep.MAX_WORKERS:
        raise Refused.of(f"--workers: must be 1 to {sweep.MAX_WORKERS}, got {args.workers}")
    if args.figure is not None:
        if args.record:
            raise Refused.of("--record: records a sweep of a grid, not --figure")
        return _sweep_figure(args, scheduler)
    check_out_file(args.out, ".jsonl" if args.json else ".csv")
    check_record(args.record)
    request = design_request(argparse.Namespace(jump_rate=None, leg_length=1.0, mass_rate=None,
                                                set=args.set))
    grid, settings, points = _sweep_plan(args, request)
    if args.resume and args.record:
        raise Refused.of("--resume: a sweep through the stack (--record) runs whole")
    from jump_sim_pkg.cli.sweep_out import SweepOut, sweep_digest
    # through the stack, rows come all at once with the goal's result: nothing to keep early
    out = SweepOut(args.out, args.json, points, sweep_digest(grid, settings, args.json),
                   args.resume, as_they_come=not args.record)
    if out.resumed:
        print(f"sweep: resuming: {out.resumed} of {len(points)} rows done already, in "
              f"{out.partial}", file=sys.stderr)
    start = time.perf_counter()
    failed: list[str] = []  # the write error that stopped the sweep
    # through the stack, a Ctrl-C cancels the sweep goal (recorded_sweep)
    with _stop_on_signals(install=not args.record) as stop:
        if args.record:
            rows = _recorded_grid(args, grid, points, request, settings, args.workers,
                                  scheduler)
            where = "through the stack's sweep node"
            for row in rows:
                out.write(row)
        else:
            rows, where = _swept_rows(args, points, settings, scheduler, out,
                                      lambda: stop.is_set() or bool(failed), failed.append)
    ran = sweep.summary(rows, time.perf_counter() - start)
    if failed:
        raise RuntimeError(f"{failed[0]}; the sweep stopped: {out.stopped()}")
    if len(out.done()) < len(points):
        print(f"sweep interrupted: {len(out.done())} of {len(points)} rows done; "
              f"{out.stopped()}", file=sys.stderr)
        print(summary_line(ran, None, where), file=sys.stderr)
        # as a shell reports a process a signal ended
        return 128 + stop.signum if stop.signum else EXIT_FAILED
    out.finish()
    resumed = f" (and {out.resumed} resumed)" if out.resumed else ""
    print(summary_line(ran, args.out, where + resumed), file=sys.stderr)
    return EXIT_OK if out.all_passed() else EXIT_FAILED


def _swept_rows(args, points, settings, scheduler: Optional[str], out, should_stop,
                on_write_error) -> tuple[list, str]:
    """The rows of a sweep in this process or on Dask, each written to `out` as it completes
    (a write error goes to on_write_error, and should_stop then stops the sweep), and where it
    ran."""
    from jump_sim_pkg.cli.sweep_out import WriteFailed
    from jump_sim_pkg.core import sweep
    chosen: list[str] = []  # where the default ran it, and why

    def on_row(row: dict) -> None:
        bar.update(1)
        try:
            out.write(row)
        except WriteFailed as error:
            on_write_error(str(error))

    with progress(len(points), "sweep", initial=out.resumed) as bar:
        rows = _on_cluster(lambda: sweep.run_sweep(
            points, settings, workers=args.workers, scheduler=scheduler, on_row=on_row,
            on_choice=chosen.append, skip=out.done(), should_stop=should_stop), scheduler)
    return rows, chosen[0] if chosen else _where_told(args.workers, scheduler)


class _Stop:
    """The first Ctrl-C (SIGINT) or SIGTERM a sweep gets, while installed: the sweep stops
    between rows and keeps every row done; a second one stops at once (KeyboardInterrupt,
    exit 130), the rows written so far in the partial file."""

    def __init__(self) -> None:
        self.signum = 0

    def is_set(self) -> bool:
        return self.signum != 0

    def __call__(self, signum, frame) -> None:
        import signal
        if self.signum:
            raise KeyboardInterrupt()
        self.signum = signum
        print(f"\njumpctl: {signal.Signals(signum).name}: the sweep stops after the rows "
              "under way (again: at once)", file=sys.stderr)


@contextlib.contextmanager
def _stop_on_signals(install: bool = True):
    """A _Stop handling SIGINT and SIGTERM while open (install=False: one never set, the
    signals left as they are)."""
    import signal
    stop = _Stop()
    old = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)
           } if install else {}
    try:
        yield stop
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _where_told(workers: Optional[int], scheduler: Optional[str]) -> str:
    """Where a sweep ran that was told where (--scheduler, --workers)."""
    if scheduler is not None:
        return f"on the Dask scheduler {scheduler}"
    if workers == 1:
        return "in this process (--workers 1)"
    return f"on a local cluster of {workers} workers (--workers)"


def _sweep_plan(args, request):
    """The grid, the shared settings and the points of a grid sweep, each checked so that a
    bad argument is refused before anything runs."""
    from jump_design_pkg import convert as design_convert
    from jump_design_pkg import model
    from jump_sim_pkg.core import sweep
    constants = design_convert.constants_from_msg(request.constants, model.Constants())
    if args.leg_length is None:
        raise Refused.of("--leg-length: required")
    grid = sweep.Grid(leg_length=grid_arg("--leg-length", args.leg_length),
                      jump_rate=grid_arg("--jump-rate", args.jump_rate),
                      force_mass_rate=grid_arg("--force-mass-rate", args.force_mass_rate),
                      mass_rate=grid_arg("--mass-rate", args.mass_rate) or [0.0],
                      force_scale=grid_arg("--force-scale", args.force_scale) or [1.0],
                      ratio=_ratio_axis(args))
    config = sweep.DEFAULT_CONFIG
    if args.landing is not None:
        import dataclasses
        config = dataclasses.replace(config, landing=LANDING_NAMES[args.landing])
    motor = None
    if args.motor is not None:
        from jump_design_pkg.catalog import load_motor
        motor = load_motor(args.motor, "--motor")
    settings = sweep.SweepSettings(constants=constants, config=config, sizing=args.sizing,
                                   motor=motor)
    points = grid.points()
    settings.check()
    return grid, settings, points


def _ratio_axis(args) -> list[float]:
    """--ratio on a sweep: an axis like the others, `optimal` (0) among its values; it
    needs --motor."""
    if args.ratio is None:
        return [0.0]
    if args.motor is None:
        raise Refused.of("--ratio: needs --motor (the ideal actuator has no transmission)")
    if args.ratio.strip().lower() == "optimal":
        return [0.0]
    values = grid_arg("--ratio", args.ratio)
    if any(not value > 0.0 for value in values):
        raise Refused.of(f"--ratio: every value must be > 0 [rad/m] (or the one word "
                         f"`optimal`), got {args.ratio!r}")
    return values


def _recorded_grid(args, grid, points, request, settings, workers: Optional[int],
                   scheduler: Optional[str]) -> list:
    """The rows of the grid as the stack's sweep node answers them, recorded into --record."""
    from jump_msgs_defs.action import SimulateSweep
    goal = SimulateSweep.Goal(
        leg_length=grid.leg_length, jump_rate=grid.jump_rate,
        force_mass_rate=grid.force_mass_rate, mass_rate=grid.mass_rate,
        force_scale=grid.force_scale, constants=request.constants,
        use_motor=settings.motor is not None, ratio=grid.ratio,
        sizing=SIZINGS.index(args.sizing), workers=workers or 0, scheduler=scheduler or "",
        settings=SimSettings(landing_mode=int(settings.config.landing) if args.landing else 0))
    if settings.motor is not None:
        from jump_design_pkg.convert import fill_motor_msg
        fill_motor_msg(goal.motor, settings.motor)
    return recorded_sweep(goal, points, args)


def _on_cluster(work, scheduler: Optional[str]):
    """work(), with a scheduler that cannot be reached or parsed reported in one line."""
    try:
        return work()
    except (Refused, BrokenPipeError):  # the grid's or the settings'; stdout closed early (a
        raise  # `| head`): neither is the address's
    except ValueError as error:  # a malformed address
        raise Refused.of(f"--scheduler {scheduler!r}: {error}") from None
    except (OSError, TimeoutError) as error:
        raise RuntimeError(f"the Dask scheduler {scheduler!r} cannot be reached: "
                           f"{type(error).__name__}: {error}") from None


def _sweep_figure(args, scheduler: Optional[str]) -> int:
    import pathlib
    from jump_sim_pkg.core import sweep, sweep_figures
    from jump_sim_pkg.core.jump import Status
    if args.figure not in sweep_figures.FIGURES:
        raise Refused.of(f"--figure: one of {sorted(sweep_figures.FIGURES)}, got {args.figure}")
    out_dir = pathlib.Path(args.out or "out/plots")
    check_out_folder(str(out_dir))
    total = len(sweep_figures.FIGURES[args.figure][1]())
    start = time.perf_counter()
    with progress(total, f"Fig. {args.figure}") as bar:
        path, rows = _on_cluster(lambda: sweep_figures.write_figure(
            args.figure, out_dir, args.workers, scheduler, on_row=lambda row: bar.update(1)),
            scheduler)
    print(summary_line(sweep.summary(rows, time.perf_counter() - start), None),
          file=sys.stderr)
    print(path)
    # The prediction held where the row passed, and where the equations say the robot cannot
    # jump (J <= 0) and MuJoCo kept it on the ground.
    held = all(row["verdict"]["passed"] or (row["sim"]["status"] == Status.NO_JUMP
                                            and row["design"].get("J_hat", 1.0) <= 0.0)
               for row in rows)
    return EXIT_OK if held else EXIT_FAILED


def cmd_up(args) -> int:
    from jump_sim_pkg.cli.up import run_foreground
    from jump_sim_pkg.ros.stack import stack_params
    check_record(args.record)
    try:
        params = stack_params(args.param, args.params_file)
    except ValueError as error:
        raise Refused.of(str(error)) from None
    return run_foreground(args.auto, params, namespace_of(args), args.record)


# How long `jumpctl down` waits for a stack's launcher to stop its nodes and end [s]: its
# nodes get 5 s each to stop (Stack.stop), a recording is finished first.
DOWN_WAIT = 60.0  # [s]


def _running(pid: int) -> bool:
    """Whether process `pid` runs: it exists and has not ended (a zombie, not yet reaped by
    its parent, has)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            return stat.read().rpartition(")")[2].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


def cmd_down(args) -> int:
    """Stop the stack `jumpctl up` runs in this ROS domain and namespace, through its daemon;
    returns once its launcher has ended."""
    from jump_sim_pkg.cli import daemon
    namespace = namespace_of(args)
    domain = os.environ.get("ROS_DOMAIN_ID") or "0"
    try:
        answer = daemon.call(namespace, {"command": "down"})
    except daemon.DaemonSilent as error:
        raise RuntimeError(f"{error}: it cannot be asked to stop") from None
    if answer is None or "down" not in answer:
        raise RuntimeError(f"no `jumpctl up` of this user serves ROS domain {domain}, namespace "
                           f"{namespace}: a stack started by `ros2 launch` or a script stops "
                           "where it was started (Ctrl-C there)")
    pid = answer["down"]["pid"]
    deadline = time.monotonic() + DOWN_WAIT
    while time.monotonic() < deadline:
        if not _running(pid):
            print(f"jump stack in ROS domain {domain}, namespace {namespace} stopped "
                  f"(jumpctl up, pid {pid})", file=sys.stderr)
            return EXIT_OK
        time.sleep(0.1)
    raise RuntimeError(f"the stack's launcher (jumpctl up, pid {pid}) was asked to stop and "
                       f"still runs after {DOWN_WAIT:g} s")


def cmd_plot(args) -> int:
    check_out_folder(args.out)
    from jump_design_pkg.plots import write_all
    for path in write_all(args.out):
        print(path)
    from jump_sim_pkg.core.motor_figures import write_motor_figures  # these simulate
    for path in write_motor_figures(args.out):
        print(path)
    return EXIT_OK
