"""Sweeps by simulation: many designs, each designed, jumped and judged. Pure Python, no ROS.

Each row is what `jumpctl jump --json` prints for that design: the design as the library
answers it (`design`), the jump measured by the same core the sim node runs (`sim`), and the
verdict of the same function and tolerances the monitor uses (`verdict`); plus the inputs
(`point`) and the row's index. A design the library refuses, one that cannot jump, a diverged
run: each is a row with a status and a reason, never an exception that ends the sweep.

Runs in this process (`workers=1`) or on Dask distributed: a local cluster started for the
sweep (one single-threaded worker process per core) or an existing scheduler's. Rows come back
in input order whatever order they finish in; a worker lost mid-sweep costs nothing but time
(Dask runs its batches again elsewhere) and each row is kept once, by its index.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
import time
from typing import Callable, Collection, Iterable, Optional, Sequence

from jump_design_pkg.drive import RATIO_RANGE, drive_of
from jump_design_pkg.errors import Refused
from jump_design_pkg import model, quantities
from jump_design_pkg.motor import Motor, check_motor
from jump_sim_pkg.core.dask_cluster import MAX_WORKERS, dask_client
from jump_sim_pkg.core.jump import SimConfig, Status, run_jump
from jump_sim_pkg.core.report import sim_report
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.core.verdict import TOLERANCE_NAMES, Tolerances, judge_run

# Most rows one sweep may have: 100 000 jumps are about an hour on two cores (bench/). A larger
# design space goes as several sweeps, or on a cluster of your own, in several sweeps.
MAX_ROWS = 100_000  # [-]
# Designs per Dask task: enough that scheduling (about 1 ms a task) stays under 5 % of the work
# (10-40 ms a design), few enough that rows keep arriving for the progress bar and feedback:
# about TASKS_PER_WORKER tasks for each worker, within [1, MAX_BATCH] designs each.
TASKS_PER_WORKER = 8  # [-]
MAX_BATCH = 32  # [designs]
# How the default (no workers, no scheduler) chooses: it runs the first PROBE_ROWS rows in
# this process, timing them, and goes on here unless a local cluster, started now, would
# finish the rest sooner: LOCAL_CLUSTER_START (the cluster up and its workers' imports to their
# first design; bench_sweep measures it) plus the rest at CLUSTER_SPEEDUP_PER_WORKER times
# this process's pace per worker, against the rest here. bench_sweep --where on a 2-core
# machine: the cluster of 2 up and its workers' imports done in 2.2-2.4 s, and 2 workers
# 1.44-1.5 times as fast as this process alone.
PROBE_ROWS = 3  # [-]
LOCAL_CLUSTER_START = 2.5  # [s]
CLUSTER_SPEEDUP_PER_WORKER = 0.72  # [-] of a worker, against this process alone
# A sweep's default simulation: no state samples (nobody reads them), the sim node's landing.
DEFAULT_CONFIG = SimConfig(sample_period=0.0)
FORCE_SCALE_RANGE = (1e-6, 1e3)  # [-], as the sim node's parameter
# sim.status of a row that never ran (its Dask task failed); not one of JumpResult.STATUS_*.
ERROR_STATUS = -1
GRID_FIELDS = ("jump_rate", "force_mass_rate", "leg_length", "mass_rate", "force_scale",
               "ratio")
GRID_UNITS = {"leg_length": "m", "ratio": "rad/m"}  # the others are pure numbers


@dataclasses.dataclass(frozen=True)
class DesignPoint:
    """One design request of a sweep: a ComputeDesign request and the force the actuator gives.

    Exactly one of jump_rate and force_mass_rate is > 0; mass_rate 0 asks for the optimum."""

    leg_length: float  # l [m]
    jump_rate: float = 0.0  # J^ to reach [-]
    force_mass_rate: float = 0.0  # F^ available [-]
    mass_rate: float = 0.0  # m^ [-]; 0 = the optimum
    force_scale: float = 1.0  # the actuator delivers force_scale * F [-]
    ratio: float = 0.0  # the motor's transmission ratio [rad/m]; 0 = its optimal one


@dataclasses.dataclass(frozen=True)
class Grid:
    """The cartesian product of values per field; each field's values in the order given.

    The rows run over the fields in GRID_FIELDS order, the last varying fastest."""

    leg_length: Sequence[float]
    jump_rate: Sequence[float] = ()
    force_mass_rate: Sequence[float] = ()
    mass_rate: Sequence[float] = (0.0,)
    force_scale: Sequence[float] = (1.0,)
    ratio: Sequence[float] = (0.0,)  # with a motor (SweepSettings.motor); 0 = the optimal

    def size(self) -> int:
        return math.prod(max(1, len(getattr(self, name))) for name in GRID_FIELDS)

    def points(self) -> list[DesignPoint]:
        """The grid's design points, checked (Refused names the first bad field)."""
        self.check()
        axes = {name: list(getattr(self, name)) or [0.0] for name in GRID_FIELDS}
        return [DesignPoint(**dict(zip(GRID_FIELDS, values)))
                for values in itertools.product(*(axes[name] for name in GRID_FIELDS))]

    def check(self) -> None:
        """Raise Refused unless every value is finite and in the range its field allows,
        exactly one of jump_rate and force_mass_rate is given, and the grid is not too large."""
        bounds = {"leg_length": model.LEG_LENGTH_RANGE, "jump_rate": model.JUMP_RATE_RANGE,
                  "force_mass_rate": model.FORCE_MASS_RATE_RANGE,
                  "mass_rate": model.MASS_RATE_RANGE, "force_scale": FORCE_SCALE_RANGE,
                  "ratio": RATIO_RANGE}
        for name in GRID_FIELDS:
            values = list(getattr(self, name))
            if name in ("leg_length", "mass_rate", "force_scale", "ratio") and not values:
                raise Refused(name, "no values: give at least one")
            low, high = bounds[name]
            for value in values:
                if not isinstance(value, (int, float)) or not math.isfinite(value):
                    raise Refused(name, f"must be finite numbers, got {value!r}")
                if name in ("mass_rate", "ratio") and value == 0.0:
                    continue  # the optimum
                if not low <= value <= high:
                    raise Refused(name, f"{value!r} is outside [{low:g}, {high:g}]")
        if bool(self.jump_rate) == bool(self.force_mass_rate):
            raise Refused("jump_rate", "give values for exactly one of jump_rate and "
                            "force_mass_rate")
        if self.size() > MAX_ROWS:
            raise Refused("grid", f"{self.size()} designs; at most {MAX_ROWS} in one sweep")


@dataclasses.dataclass(frozen=True)
class SweepSettings:
    """What every row of a sweep shares."""

    constants: model.Constants = model.Constants()
    config: SimConfig = DEFAULT_CONFIG  # force_scale comes from each point
    tolerances: Tolerances = Tolerances()
    id_prefix: str = "sweep-"  # row i's design id is f"{id_prefix}{i}"
    sizing: str = "paper"  # how every row's leg is sized, one of model.SIZINGS
    # A given m^ whose F^ cannot lift the body (the paper's point A) is refused by the library;
    # with this set, its robot is built anyway and jumped, so the simulation shows it stays down.
    simulate_unliftable: bool = False
    # A DC motor drives every row's stroke at the row's ratio (None: the ideal actuator).
    motor: Optional[Motor] = None

    def check(self) -> None:
        """Raise Refused naming the first bad constant or setting."""
        if self.motor is not None:
            check_motor(self.motor)
        if self.sizing not in model.SIZINGS:
            raise Refused("sizing", f"must be one of {', '.join(model.SIZINGS)}, "
                            f"got {self.sizing!r}")
        model.check_constants(self.constants)
        try:
            dataclasses.replace(self.config, force_scale=1.0).check()
        except ValueError as error:
            field, _, reason = str(error).partition(": ")
            raise Refused(f"settings.{field}", reason) from None
        for name in TOLERANCE_NAMES:
            value = getattr(self.tolerances, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise Refused(f"tolerances.{name}", f"must be finite and >= 0, got {value!r}")


def run_point(point: DesignPoint, settings: SweepSettings, index: int = 0) -> dict:
    """One row: design the point, jump it, judge it. Never raises for a fault of the design."""
    design_id = f"{settings.id_prefix}{index}"
    start = time.perf_counter()
    try:
        design, objective = model.solve_design(
            point.leg_length, jump_rate=point.jump_rate, mass_rate=point.mass_rate,
            force_mass_rate=point.force_mass_rate, c=settings.constants,
            sizing=settings.sizing)
    except Refused as error:
        design = _unliftable(point, settings) if settings.simulate_unliftable else None
        if design is None:
            return _unsimulated_row(index, point, design_id, int(Status.REJECTED),
                                    f"design refused: {error}",
                                    f"the design was refused: {error}",
                                    wall_time=time.perf_counter() - start)
        objective = 0
    robot = RobotSpec.of_design(design)
    drive = None
    if settings.motor is not None:
        try:
            drive = drive_of(design, settings.motor, point.ratio)
        except Refused as error:
            return _unsimulated_row(index, point, design_id, int(Status.REJECTED),
                                    f"motor refused: {error}", f"the motor was refused: {error}",
                                    wall_time=time.perf_counter() - start)
        robot = robot.driven_by(settings.motor, drive.ratio)
    report = model.design_report(design, objective, design_id, drive)
    config = dataclasses.replace(settings.config, force_scale=point.force_scale)
    outcome = run_jump(robot, config)
    sim = sim_report(outcome, report["l_acc"], report["P_buc"])
    verdict = judge_run(report, sim, settings.tolerances)  # as the monitor judges it
    return {"index": index, "point": dataclasses.asdict(point), "design": report, "sim": sim,
            "verdict": verdict}


def _unliftable(point: DesignPoint, settings: SweepSettings) -> Optional[model.Design]:
    """The robot of a given m^ and F^ that cannot lift its body, if that is all that is wrong."""
    if not (point.force_mass_rate > 0.0 and point.mass_rate > 0.0):
        return None
    design = model.design_for_force_mass_rate(point.force_mass_rate, point.mass_rate,
                                              point.leg_length, settings.constants)
    finite = all(math.isfinite(value) for key, value in design.scalar().items()
                 if key not in ("v_acc", "v_jum", "h_max", "t_acc", "power_peak",
                                "specific_power", "P_land", "P_land_locked",
                                "margin_landing", "margin_landing_locked"))  # NaN where it cannot lift: by definition
    return design if finite and float(design.rho_act) > 0.0 and design.J_hat <= 0.0 else None


def _unsimulated_row(index: int, point: DesignPoint, design_id: str, status: int,
                     message: str, reason: str, missing: bool = False,
                     wall_time: float = 0.0) -> dict:
    """A row with no jump: a design refused (STATUS_REJECTED), or a batch Dask could not run
    (ERROR_STATUS: it gave up after workers died running it)."""
    return {"index": index, "point": dataclasses.asdict(point), "design": {"design_id": design_id},
            "sim": {"status": status, "message": message, "steps": 0, "flight_steps": 0,
                    "wall_time": wall_time},
            "verdict": {"passed": False, "missing": missing, "reason": f"FAIL: {reason}"}}


def run_batch(points: Sequence[DesignPoint], indices: Sequence[int],
              settings: SweepSettings) -> list[dict]:
    """The rows of a sweep's points, each with its index in the sweep; a Dask task."""
    return [run_point(point, settings, index) for point, index in zip(points, indices)]


def batch_size(rows: int, workers: int) -> int:
    """Designs per task for `rows` designs on `workers` workers (see TASKS_PER_WORKER)."""
    return max(1, min(MAX_BATCH, math.ceil(rows / (TASKS_PER_WORKER * max(1, workers)))))


OnRow = Callable[[dict], None]


def run_sweep(points: Sequence[DesignPoint], settings: SweepSettings = SweepSettings(), *,
              workers: Optional[int] = None, scheduler: Optional[str] = None,
              on_row: Optional[OnRow] = None,
              should_stop: Optional[Callable[[], bool]] = None,
              on_choice: Optional[Callable[[str], None]] = None,
              skip: Collection[int] = (), max_workers: int = MAX_WORKERS
              ) -> list[Optional[dict]]:
    """Every point's row, in input order.

    workers=1 without a scheduler runs here, one after the other; a scheduler (an address,
    e.g. tcp://host:8786: a cluster already warm) or workers > 1 (a local cluster of that many
    processes started for this sweep) run it on Dask. With neither, the sweep chooses
    (choose_where): here, or on a local cluster of one worker per core where that is sooner;
    on_choice, if given, gets one line saying which and why. Rows are the same wherever they
    ran. on_row gets each row as it completes (in completion order). should_stop is asked
    between rows: once it answers True, nothing more is started, pending work is cancelled
    and the rows not done are None. The points whose indices are in `skip` (rows a resumed
    sweep has already) are not run: their rows are None. A chosen local cluster has at most
    max_workers workers.
    """
    settings.check()
    if settings.motor is None and any(point.ratio != 0.0 for point in points):
        raise Refused("ratio", "needs a motor: the ideal actuator has no transmission")
    rows: list[Optional[dict]] = [None] * len(points)
    skipped = set(skip)
    todo = [index for index in range(len(points)) if index not in skipped]
    if not todo:
        return rows
    if scheduler is None and workers is None:
        started = time.perf_counter()
        probe = todo[:PROBE_ROWS]
        if (not _run_here(points, settings, rows, on_row, should_stop, probe)
                or (should_stop is not None and should_stop())):
            return rows  # stopped: nothing more is started
        todo = todo[len(probe):]
        workers, why = choose_where(len(todo), (time.perf_counter() - started) / len(probe),
                                    min(max_workers, len(os.sched_getaffinity(0)) or 1))
        if on_choice is not None:
            on_choice(why)
    if not todo or (scheduler is None and workers == 1):
        _run_here(points, settings, rows, on_row, should_stop, todo)
        return rows
    with dask_client(workers, scheduler) as client:
        _run_on_dask(client, points, settings, rows, on_row, should_stop, todo)
    return rows


def choose_where(rows_left: int, seconds_per_row: float, cores: int) -> tuple[int, str]:
    """Where the default runs the rows left: (1, why) in this process, or (workers, why) on a
    local cluster of a worker per core (at most MAX_WORKERS) started for them, whichever the
    estimate finishes sooner."""
    cores = min(cores, MAX_WORKERS)
    here = rows_left * seconds_per_row
    speedup = max(1.0, CLUSTER_SPEEDUP_PER_WORKER * cores)
    cluster = LOCAL_CLUSTER_START + here / speedup
    pace = f"{1e3 * seconds_per_row:.0f} ms a design"
    if cores < 2 or here <= cluster:
        return 1, (f"in this process: the {rows_left} designs left take about {here:.1f} s "
                   f"here ({pace}), a local cluster about {cluster:.1f} s with its start")
    return cores, (f"on a local cluster of {cores} workers: the {rows_left} designs left take "
                   f"about {cluster:.1f} s there with its {LOCAL_CLUSTER_START:g} s start, "
                   f"{here:.1f} s here ({pace})")


def _run_here(points: Sequence[DesignPoint], settings: SweepSettings,
              rows: list[Optional[dict]], on_row: Optional[OnRow],
              should_stop: Optional[Callable[[], bool]], todo: Sequence[int]) -> bool:
    """The rows of indices `todo` in this process, one after the other; False where
    should_stop stopped it first."""
    for index in todo:
        if should_stop is not None and should_stop():
            return False
        rows[index] = run_point(points[index], settings, index)
        if on_row is not None:
            on_row(rows[index])
    return True


def _run_on_dask(client, points: Sequence[DesignPoint], settings: SweepSettings,
                 rows: list[Optional[dict]], on_row: Optional[OnRow],
                 should_stop: Optional[Callable[[], bool]], todo: Sequence[int]) -> None:
    """The rows of indices `todo` on the client's cluster, in batches."""
    from distributed import as_completed
    workers = max(1, len(client.scheduler_info(n_workers=-1).get("workers", {})))
    size = batch_size(len(todo), workers)
    settings_future = client.scatter(settings, broadcast=True)
    batches = [list(todo[start:start + size]) for start in range(0, len(todo), size)]
    futures = [client.submit(run_batch, [points[i] for i in batch], batch, settings_future,
                             pure=False) for batch in batches]
    indices_of = {future.key: batch for future, batch in zip(futures, batches)}
    completed = as_completed(futures)
    try:
        for future in completed:
            try:
                batch = future.result()
            except Exception as error:  # noqa: BLE001 - a lost task is rows with a reason
                reason = f"not simulated: the sweep's task failed: {type(error).__name__}: {error}"
                batch = [_unsimulated_row(i, points[i], f"{settings.id_prefix}{i}",
                                          ERROR_STATUS, reason, reason, missing=True)
                         for i in indices_of[future.key]]
            for row in batch:
                if rows[row["index"]] is None:  # each row once, whoever ran its batch
                    rows[row["index"]] = row
                    if on_row is not None:
                        on_row(row)
            if should_stop is not None and should_stop():
                break
    finally:
        client.cancel([future for future in futures if not future.done()])


def grid_values(text: str) -> list[float]:
    """Values from the command line: a number, a comma list (0.4,2) or a range
    START:STOP:COUNT[:lin|:log] (both ends included); ValueError says what is wrong."""
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) not in (3, 4):
            raise ValueError(f"{text!r}: a range is START:STOP:COUNT[:lin|:log]")
        spacing = parts[3] if len(parts) == 4 else "lin"
        if spacing not in ("lin", "log"):
            raise ValueError(f"{text!r}: spacing must be lin or log, got {spacing!r}")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise ValueError(f"{text!r}: START and STOP must be numbers, COUNT an integer") \
                from None
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise ValueError(f"{text!r}: START and STOP must be finite")
        if count < 1 or count > MAX_ROWS:
            raise ValueError(f"{text!r}: COUNT must be 1 to {MAX_ROWS}")
        if count == 1:
            return [start]
        if spacing == "log":
            if start <= 0.0 or stop <= 0.0:
                raise ValueError(f"{text!r}: a log range needs START and STOP > 0")
            ratio = (stop / start) ** (1.0 / (count - 1))
            values = [start * ratio ** i for i in range(count)]
        else:
            values = [start + (stop - start) * i / (count - 1) for i in range(count)]
        values[-1] = stop  # exactly the end the user wrote
        return values
    values = []
    for item in text.split(","):
        try:
            values.append(float(item))
        except ValueError:
            raise ValueError(f"{text!r}: not a number: {item.strip()!r}") from None
    return values


# --- the table ------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Column:
    name: str  # CSV header, with the unit appended
    unit: str
    section: str  # the row's part it comes from: point, design, sim or verdict
    key: str


def _columns() -> tuple[Column, ...]:
    inputs = [Column(f"requested_{name}", GRID_UNITS.get(name, "-"), "point", name)
              for name in GRID_FIELDS]
    design = [Column(q.key, q.unit, "design", q.key) for q in quantities.DESIGN
              if q.key in ("m_hat", "M", "d", "F", "F_hat", "P_buc", "P_str",
                           "margin_stroke", "P_land", "margin_landing", "P_land_locked")]
    checked = []
    for name, predicted, unit in (("h_max", "h_max", "m"), ("jump_rate", "J_hat", "-"),
                                  ("v_liftoff", "v_jum", "m/s"), ("e_los", "e_los", "-")):
        # the prediction judged: the ideal actuator's, or the motor's (verdict.judge_run)
        checked += [Column(f"predicted_{name}", unit, "verdict", f"predicted_{name}"),
                    Column(f"measured_{name}", unit, "sim", name),
                    Column(f"{name}_rel_error", "-", "verdict", f"{name}_rel_error")]
    loads = [Column("peak_leg_load_stroke", "N", "sim", "peak_leg_load_stroke"),
             Column("leg_load_margin_stroke", "-", "sim", "leg_load_margin_stroke"),
             Column("peak_leg_load_landing", "N", "sim", "peak_leg_load_landing"),
             Column("leg_load_margin_landing", "-", "sim", "leg_load_margin_landing"),
             Column("stroke_load_rel_error", "-", "verdict", "stroke_load_rel_error"),
             Column("landing_load_rel_error", "-", "verdict", "landing_load_rel_error")]
    motor = [Column("motor_ratio", "rad/m", "motor", "ratio"),
             Column("motor_ratio_optimal", "rad/m", "motor", "ratio_optimal"),
             Column("motor_mass_share", "-", "motor", "mass_share"),
             Column("predicted_stroke_time", "s", "verdict", "predicted_stroke_time"),
             Column("measured_stroke_time", "s", "sim", "stroke_time"),
             Column("predicted_actuator_power", "W", "verdict", "predicted_actuator_power"),
             Column("measured_actuator_power", "W", "sim", "peak_actuator_power")]
    outcome = [Column("status", "", "sim", "status"), Column("passed", "", "verdict", "passed"),
               Column("leg_load_ok", "", "verdict", "leg_load_ok"),
               Column("steps", "-", "sim", "steps"),
               Column("flight_steps", "-", "sim", "flight_steps"),
               Column("wall_time", "s", "sim", "wall_time"),
               Column("design_id", "", "design", "design_id"),
               Column("reason", "", "verdict", "reason")]
    # a row's index in the grid first: a table written as rows complete (jumpctl sweep's
    # partial file) has them in completion order
    return tuple([Column("index", "", "row", "index")]
                 + inputs + design + checked + loads + motor + outcome)


COLUMNS = _columns()


def header() -> list[str]:
    """The CSV header: each column's name with its unit in brackets ([-] for a pure number)."""
    return [f"{c.name} [{c.unit}]" if c.unit else c.name for c in COLUMNS]


def table_row(row: dict) -> list:
    """A row's CSV cells; the status by name, empty where the row has no such figure."""
    cells = []
    for c in COLUMNS:
        section = (row if c.section == "row" else (row["design"].get("motor") or {})
                   if c.section == "motor" else row[c.section])
        value = section.get(c.key, "")
        if c.key == "status":
            value = Status(value).name if value != ERROR_STATUS else "ERROR"
        cells.append(value)
    return cells


def summary(rows: Iterable[Optional[dict]], wall_time: float) -> dict:
    """Rows, passed, failed, worst |h_max error| and worst landing margin, wall time [s]."""
    done = [row for row in rows if row is not None]
    errors = [abs(row["verdict"]["h_max_rel_error"]) for row in done
              if math.isfinite(row["verdict"].get("h_max_rel_error", math.inf))
              and row["sim"]["status"] == Status.OK]
    margins = [row["sim"]["leg_load_margin_landing"] for row in done
               if row["sim"].get("leg_load_margin_landing", 0.0) > 0.0]
    passed = sum(bool(row["verdict"]["passed"]) for row in done)
    return {"rows": len(done), "passed": passed, "failed": len(done) - passed,
            "worst_abs_h_max_rel_error": max(errors, default=math.nan),
            "worst_landing_margin": min(margins, default=math.nan), "wall_time": wall_time}
