"""The paper's Figs. 5 and 8 by simulation: sweeps of MuJoCo jumps drawn against the design
equations' lines (matplotlib, no ROS)."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Callable, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from jump_design_pkg import model  # noqa: E402
from jump_design_pkg.plots import F_HAT_PAPER, J_PAPER, M_PAPER, PAPER  # noqa: E402

from jump_sim_pkg.core import sweep  # noqa: E402
from jump_sim_pkg.core.jump import Landing, Status  # noqa: E402

FIG5_LEG_LENGTHS = "0.01:1:20:log"  # [m], the paper's range
FIG8_MASS_RATES = "0.005:30:40:log"  # [-]: reaches below the paper's point A at F^ = 6.44


def figure_5_points() -> list[sweep.DesignPoint]:
    """Fig. 5: the design example (J = 0.92, m^ = 1.9, Table II) at 20 leg lengths."""
    return sweep.Grid(leg_length=sweep.grid_values(FIG5_LEG_LENGTHS), jump_rate=[J_PAPER],
                      mass_rate=[M_PAPER]).points()


def figure_8_points() -> list[sweep.DesignPoint]:
    """Fig. 8: l = 1 m, F^ = 6.44 held, m^ over the range."""
    return sweep.Grid(leg_length=[1.0], force_mass_rate=[F_HAT_PAPER],
                      mass_rate=sweep.grid_values(FIG8_MASS_RATES)).points()


def draw_figure_5(rows: list[dict], path: pathlib.Path) -> None:
    """F and h_max against l, log-log: the equations' lines and the simulated points."""
    l_line = np.logspace(-2, 0, 100)
    line = model.design_for_jump_rate(J_PAPER, M_PAPER, l_line, PAPER)
    done = [row for row in rows if row["sim"]["status"] == Status.OK]
    l_sim = [row["design"]["l"] for row in done]
    fig, (ax_f, ax_h) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax_f.loglog(l_line, line.F, "C3-", label="F, eq. (23)")
    ax_f.loglog(l_sim, [row["design"]["F"] for row in done], "C3o", mfc="none",
                label="F of the simulated robots")
    ax_f.set_ylabel("actuator force F [N]")
    ax_h.loglog(l_line, line.h_max, "C0-", label="h_max predicted, eq. (21)")
    ax_h.loglog(l_sim, [row["sim"]["h_max"] for row in done], "C0o", mfc="none",
                label="h_max measured by MuJoCo")
    worst = max((abs(row["verdict"]["h_max_rel_error"]) for row in done), default=float("nan"))
    ax_h.set_ylabel("h_max [m]")
    ax_h.set_title(f"{len(done)} jumps simulated; worst |h_max error| {100 * worst:.3f} %",
                   fontsize=9)
    for ax in (ax_f, ax_h):
        ax.set_xlabel("leg length l [m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper left")
    fig.suptitle(f"Fig. 5 by simulation: J = {J_PAPER}, m^ = {M_PAPER}, Table II "
                 f"(F^ = {float(line.F_hat[0]):.3f})")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def draw_figure_8(rows: list[dict], path: pathlib.Path) -> None:
    """J against m^ at F^ = 6.44, l = 1 m: the equations' curve, the simulated points, the
    designs that did not leave the ground, and both optima."""
    m_line = np.logspace(np.log10(rows[0]["point"]["mass_rate"]),
                         np.log10(rows[-1]["point"]["mass_rate"]), 400)
    j_line = model.jump_rate_for_force_mass_rate(F_HAT_PAPER, m_line, PAPER.k_act)
    m_opt, j_opt = model.optimal_mass_rate_max_jump(F_HAT_PAPER, PAPER.k_act)
    jumped = [row for row in rows if row["sim"]["status"] == Status.OK]
    stayed = [row for row in rows if row["sim"]["status"] == Status.NO_JUMP]
    fig, ax = plt.subplots(figsize=(8, 4.8))
    ax.semilogx(m_line, np.maximum(j_line, 0.0), "C0-", label="J predicted, eq. (22)")
    ax.semilogx([row["point"]["mass_rate"] for row in jumped],
                [row["sim"]["jump_rate"] for row in jumped], "C0o", mfc="none",
                label="J measured by MuJoCo")
    if stayed:
        ax.semilogx([row["point"]["mass_rate"] for row in stayed], [0.0] * len(stayed), "kx",
                    label="did not leave the ground in MuJoCo (below point A)")
        stayed_m = [row["point"]["mass_rate"] for row in stayed]
        above = not jumped or min(stayed_m) > max(row["point"]["mass_rate"] for row in jumped)
        edge = min(stayed_m) if above else max(stayed_m)  # the one next to the jumps
        ax.annotate("A", (edge, 0.0), textcoords="offset points", xytext=(4, 8))
    ax.axvline(float(m_opt), color="C0", ls=":", lw=1)
    if jumped:
        best = max(jumped, key=lambda row: row["sim"]["jump_rate"])
        ax.semilogx([best["point"]["mass_rate"]], [best["sim"]["jump_rate"]], "C3*", ms=12,
                    label=f"simulated optimum: J = {best['sim']['jump_rate']:.4f} at "
                          f"m^ = {best['point']['mass_rate']:.3g} (of the grid)")
    ax.plot([], [], "C0:", label=f"predicted optimum: J = {float(j_opt):.4f} at "
                                 f"m^ = {float(m_opt):.4f}")
    ax.set_xlabel("mass rate m^ [-]")
    ax.set_ylabel("jumping rate J [-]")
    ax.set_ylim(-0.05, 1.25 * max(float(j_opt), 0.1))  # room for the legend above the curve
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"Fig. 8 by simulation: F^ = {F_HAT_PAPER} held, l = 1 m, Table II")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


FIGURES: dict[int, tuple[str, Callable[[], list], Callable]] = {
    5: ("fig5_sim_force_h_max.png", figure_5_points, draw_figure_5),
    8: ("fig8_sim_jump_at_fixed_force.png", figure_8_points, draw_figure_8),
}


def write_figure(number: int, out_dir: pathlib.Path, workers: Optional[int] = None,
                 scheduler: Optional[str] = None,
                 on_row: Optional[Callable[[dict], None]] = None) -> tuple[pathlib.Path, list]:
    """Sweep Fig. `number`'s designs and draw it into out_dir; (the PNG's path, the rows)."""
    name, points_of, draw = FIGURES[number]
    # Both figures are about the jump: the landing is not simulated (at m^ below 0.01 a braked
    # landing does not come to rest within the run's limit, and it would only cost time here).
    settings = sweep.SweepSettings(config=dataclasses.replace(sweep.DEFAULT_CONFIG,
                                                              landing=Landing.NONE),
                                   simulate_unliftable=True, id_prefix=f"fig{number}-")
    rows = sweep.run_sweep(points_of(), settings, workers=workers, scheduler=scheduler,
                           on_row=on_row)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / name
    draw([row for row in rows if row is not None], path)
    return path, rows
