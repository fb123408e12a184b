"""How jumpctl prints: the design and jump tables, the live line of a running jump, a
trajectory's CSV, a sweep's progress and summary."""

from __future__ import annotations

import contextlib
import math
import sys
from typing import Optional

from jump_design_pkg import quantities
from jump_design_pkg.quantities import CONSTANT_FIELDS, MOTOR, MOTOR_DRIVE, UNITS
from jump_msgs_defs.msg import JumpState


# Rows of the design table: (key, label)
DESIGN_ROWS = [(q.key, q.label) for q in quantities.DESIGN]


def format_table(rows: list[tuple[str, str, str]]) -> str:
    width = [max(len(row[i]) for row in rows) for i in range(3)]
    return "\n".join(f"{a:<{width[0]}}  {b:>{width[1]}}  {c}" for a, b, c in rows)


def design_table(design: dict) -> str:
    """A readable table of a design dict (the JSON keys) with units."""
    rows = [(label, f"{design[key]:.6g}", UNITS[key]) for key, label in DESIGN_ROWS]
    rows.append(("m^ chosen by the service", str(design["mass_rate_optimal"]).lower(), ""))
    rows.append(("leg sizing", design["sizing"], ""))
    rows.append(("limits broken", ", ".join(design["limits_broken"]) or "none", ""))
    rows += [(f"constant {key}", f"{design[key]:.6g}", UNITS[key]) for key in CONSTANT_FIELDS]
    text = format_table(rows)
    motor = design.get("motor")
    if motor is not None:
        text += "\n\n" + motor_table(motor)
    return text


def motor_table(motor: dict) -> str:
    """The motor block of a design: its figures, its drive's predictions, its findings."""
    rows = [("motor", motor["name"] or "(unnamed)", "")]
    rows += [(q.label, f"{motor[q.key]:.6g}", q.unit) for q in MOTOR]
    rows.append(("ratio chosen as the optimum", str(motor["ratio_is_optimal"]).lower(), ""))
    rows += [(q.label, f"{motor[q.key]:.6g}", q.unit) for q in MOTOR_DRIVE]
    return format_table(rows) + "".join(f"\n- {line}" for line in motor["findings"])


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
    text += format_table(rows)
    text += (f"\n(leg-load rows: predicted column is the buckling load P_buc)\n"
             f"sim: {s['message']}; {s['steps']} steps of {s['settings']['timestep']:.3g} s, "
             f"landing {s['settings']['landing_mode']}, force_scale {s['settings']['force_scale']:g}, "
             f"contact/stop stiffness {s['settings']['contact_stiffness']:.4g} N/m, "
             f"MuJoCo {s['mujoco_version']}\n")
    text += f"verdict: {v['reason']}"
    return text


def write_trajectory(trajectory, path: str) -> None:
    """A JumpTrajectory as CSV: a column per array, each header with its unit (time [s],
    phase by name, then JumpState's fields, SI units), a row per state."""
    import csv
    from jump_sim_pkg.ros.convert import STATE_FIELDS, STATE_UNITS
    header = ["time [s]", "phase"] + [f"{field} [{STATE_UNITS[field]}]" for field in STATE_FIELDS]
    names = _phase_names()
    phases = [names.get(phase, str(phase)) for phase in trajectory.phase]
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(header)
        writer.writerows(zip(trajectory.time, phases,
                             *(getattr(trajectory, field) for field in STATE_FIELDS)))
    print(f"wrote {len(trajectory.time)} states to {path}", file=sys.stderr)


def _phase_names() -> dict[int, str]:
    """Each phase's value by its name (stroke, flight, ...), from the message's constants:
    the core's Phase would cost a call its imports."""
    return {getattr(JumpState, name): name.removeprefix("PHASE_").lower()
            for name in dir(JumpState) if name.startswith("PHASE_")}


class LiveLine:
    """A jump's action feedback (convert.state_to_dict's dicts) on stderr while it runs: on a
    terminal one line, rewritten in place, that stays as the run's last state; elsewhere (a
    log, a pipe) a line at each phase change. A stderr that has gone (a closed pipe) is
    passed over: the jump goes on."""

    def __init__(self, out=None) -> None:
        self._out = out if out is not None else sys.stderr
        self._tty = self._out.isatty()
        self._names = _phase_names()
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


def finite_or_none(value):
    """JSON has no NaN or infinity: a figure that does not exist (a refused design's) is null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: finite_or_none(item) for key, item in value.items()}
    return value


def progress(total: int, label: str, initial: int = 0):
    from tqdm import tqdm
    return tqdm(total=total, desc=label, unit="design", file=sys.stderr, mininterval=0.5,
                dynamic_ncols=True, initial=initial)


def _percent(fraction: float) -> str:
    return f"{100 * fraction:.4f} %" if math.isfinite(fraction) else "none (no jump measured)"


def summary_line(summary: dict, out: Optional[str], where: str = "") -> str:
    """A sweep's one closing line: its counts, worst figures, wall time, where it ran and
    where its table went."""
    margin = summary["worst_landing_margin"]
    landing = (f"worst landing margin {margin:.4g}" if math.isfinite(margin)
               else "no landing loads")
    return (f"sweep: {summary['rows']} rows, {summary['passed']} passed, {summary['failed']} "
            f"failed; worst |h_max error| {_percent(summary['worst_abs_h_max_rel_error'])}, "
            f"{landing}; "
            f"{summary['wall_time']:.2f} s" + (f" {where}" if where else "")
            + (f"; table in {out}" if out else ""))
