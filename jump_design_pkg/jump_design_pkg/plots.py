"""The paper's figures 4, 6, 7 and 8, and the strict sizing and the foot beyond it, drawn from
the design library (matplotlib, no ROS)."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from jump_design_pkg import model  # noqa: E402

PAPER = model.Constants()
J_PAPER = 0.92  # jump rate of the design example [-]
M_PAPER = 1.9  # mass rate of the design example [-]
F_HAT_PAPER = 6.44  # jumping force mass rate the paper reports [-]


def _fit_exponent(x: np.ndarray, y: np.ndarray) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def figure_4(path: pathlib.Path) -> None:
    """Leg diameter d and total mass M against leg length l, log-log, with fitted exponents."""
    l = np.logspace(-2, 0, 50)  # [m]
    design = model.design_for_jump_rate(J_PAPER, M_PAPER, l, PAPER)
    fig, (ax_d, ax_m) = plt.subplots(1, 2, figsize=(10, 4.5))
    ax_d.loglog(l, design.d, "C0o-", ms=3, label=f"d ∝ l^{_fit_exponent(l, design.d):.4f} (fit)")
    ax_m.loglog(l, design.M, "C3o-", ms=3, label=f"M ∝ l^{_fit_exponent(l, design.M):.4f} (fit)")
    ax_d.set_ylabel("leg diameter d [m]")
    ax_m.set_ylabel("total mass M [kg]")
    for ax in (ax_d, ax_m):
        ax.set_xlabel("leg length l [m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper left")
    fig.suptitle(f"Fig. 4: elastic similarity (J = {J_PAPER}, m^ = {M_PAPER}, Table II)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figure_6(path: pathlib.Path) -> None:
    """Loss coefficient e_los against mass rate m^."""
    m_hat = np.linspace(0.0, 20.0, 400)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(m_hat, model.loss_coefficient(m_hat), "C0-", label="e_los = m^ / (m^ + 1)")
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.axvline(M_PAPER, color="C2", lw=0.8, ls="--", label=f"design example m^ = {M_PAPER}")
    ax.set_xlabel("mass rate m^ = m_b / m_l [-]")
    ax.set_ylabel("loss coefficient e_los [-]")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title("Fig. 6: velocity kept at the catch")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _mass_rates() -> np.ndarray:
    return np.logspace(np.log10(0.05), np.log10(float(model.max_mass_rate(PAPER.k_act)) * 0.97),
                       600)


def figure_7(path: pathlib.Path) -> None:
    """Needed F^ and F against m^ at J = 0.92, l = 1 m; the F^ minimum marked."""
    m_hat = _mass_rates()
    design = model.design_for_jump_rate(J_PAPER, m_hat, 1.0, PAPER)
    m_opt, f_hat_opt = model.optimal_mass_rate_min_force(J_PAPER, PAPER.k_act)
    asymptote = float(model.total_mass(1.0, 1.0, PAPER)) * PAPER.g * (J_PAPER + 1.0)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax_f = ax.twinx()
    a, = ax.semilogx(m_hat, design.F_hat, "C0-", label="needed F^")
    b, = ax.semilogx([m_opt], [f_hat_opt], "C0o",
                     label=f"min F^ = {float(f_hat_opt):.3f} at m^ = {float(m_opt):.3f}")
    c, = ax_f.semilogx(m_hat, design.F, "C3--", label="F")
    d = ax_f.axhline(asymptote, color="C3", lw=0.8, ls=":",
                     label=f"F -> M g (J + 1) = {asymptote:.4g} N")
    ax.set_xlabel("mass rate m^ [-]")
    ax.set_ylabel("jumping force mass rate F^ [-]", color="C0")
    ax_f.set_ylabel("actuator force F [N]", color="C3")
    ax.set_ylim(0.0, 30.0)
    ax_f.set_ylim(0.0, 3.0 * asymptote)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(handles=[a, b, c, d], loc="upper center")
    ax.set_title(f"Fig. 7: J = {J_PAPER} held, l = 1 m")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figure_8(path: pathlib.Path) -> None:
    """Reached J and F against m^ at F^ = 6.44 held, l = 1 m; the no-jump region marked."""
    m_hat = _mass_rates()
    design = model.design_for_force_mass_rate(F_HAT_PAPER, m_hat, 1.0, PAPER)
    m_opt, j_opt = model.optimal_mass_rate_max_jump(F_HAT_PAPER, PAPER.k_act)
    no_jump = design.J_hat <= 0.0
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax_f = ax.twinx()
    a, = ax.semilogx(m_hat, np.where(no_jump, 0.0, design.J_hat), "C0-", label="reached J")
    b, = ax.semilogx([m_opt], [j_opt], "C0o",
                     label=f"max J = {float(j_opt):.3f} at m^ = {float(m_opt):.3f}")
    c, = ax_f.semilogx(m_hat, design.F, "C3--", label="F")
    handles = [a, b, c]
    if np.any(no_jump):
        edges = m_hat[no_jump]
        for start, stop in _runs(m_hat, no_jump):
            span = ax.axvspan(start, stop, color="0.85", label="no jump: F (m^+1) <= m^ M g")
        handles.append(span)
        point_a = float(edges.min()) if edges.min() > m_hat[0] else float(edges.max())
        ax.annotate("A", (point_a, 0.0), textcoords="offset points", xytext=(4, 8))
    ax.set_xlabel("mass rate m^ [-]")
    ax.set_ylabel("jumping rate J [-]", color="C0")
    ax_f.set_ylabel("actuator force F [N]", color="C3")
    ax.set_ylim(bottom=0.0)
    ax_f.set_ylim(bottom=0.0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(handles=handles, loc="upper right")
    ax.set_title(f"Fig. 8: F^ = {F_HAT_PAPER} held, l = 1 m")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _runs(x: np.ndarray, mask: np.ndarray):
    """(start, stop) x-intervals where mask is true."""
    start = None
    for value, flag in zip(x, mask):
        if flag and start is None:
            start = value
        if not flag and start is not None:
            yield start, value
            start = None
    if start is not None:
        yield start, x[-1]


def _sized(l: float, sizing: str, solve_foot: bool) -> model.Design:
    return model.solve_design(l, jump_rate=J_PAPER, mass_rate=M_PAPER, c=PAPER,
                              sizing=sizing, solve_foot=solve_foot)[0]


def figure_sizing(path: pathlib.Path) -> None:
    """Beyond the paper: the leg diameter d, the total mass M, the leg's margins and the solved
    foot against l, for the paper's sizing and the strict one, on rigid ground and on the
    stiffest foot that keeps the braked landing within P_buc (docs/model.md)."""
    l = np.logspace(-2, 0, 25)  # [m]
    runs = {("paper", False): [], ("strict", False): [], ("paper", True): [],
            ("strict", True): []}
    for key, designs in runs.items():
        designs.extend(_sized(float(x), *key) for x in l)

    def values(key, attr):
        return np.array([float(getattr(d, attr)) for d in runs[key]])

    fig, ((ax_d, ax_m), (ax_margin, ax_foot)) = plt.subplots(2, 2, figsize=(11, 8.5))
    styles = {("paper", False): ("C0o-", "paper sizing (13)"),
              ("strict", False): ("C3s-", "strict, rigid ground"),
              ("strict", True): ("C2^--", "strict, on the solved foot (the paper's leg here)")}
    for key, (style, label) in styles.items():
        ax_d.loglog(l, values(key, "d"), style, ms=3, label=label)
        ax_m.loglog(l, values(key, "M"), style, ms=3, label=label)
    ax_d.set_ylabel("leg diameter d [m]")
    ax_m.set_ylabel("total mass M [kg]")
    for key, attr, style, label in (
            (("paper", False), "margin_stroke", "C1-", "push, rigid ground"),
            (("paper", True), "margin_stroke", "C1--", "push, on the solved foot"),
            (("paper", False), "margin_landing", "C0-", "braked landing, rigid ground"),
            (("paper", True), "margin_landing", "C2--", "braked landing, on the solved foot")):
        ax_margin.loglog(l, values(key, attr), style, label=label)
    ax_margin.axhline(1.0, color="k", lw=0.8, ls=":", label="P_buc = load")
    ax_margin.set_ylabel("margin P_buc / load, paper's leg [-]")
    k_foot = np.array([d.constants.k_foot for d in runs[("paper", True)]])
    ax_foot.loglog(l, k_foot, "C2o-", ms=3, label="k_foot [N/m]")
    ax_foot.loglog(l, k_foot / values(("paper", True), "k_leg"), "C4s-", ms=3,
                   label="k_foot / k_leg [-]")
    ax_foot.set_ylabel("the stiffest foot that holds")
    for ax in (ax_d, ax_m, ax_margin, ax_foot):
        ax.set_xlabel("leg length l [m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(f"The leg sized for its loads (J = {J_PAPER}, m^ = {M_PAPER}, Table II, "
                 "k_saf = 1)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


FIGURES = {"fig4_diameter_mass.png": figure_4, "fig6_loss_coefficient.png": figure_6,
           "fig7_force_at_fixed_jump.png": figure_7, "fig8_jump_at_fixed_force.png": figure_8,
           "sizing_diameter_mass_foot.png": figure_sizing}


def write_all(out_dir: str) -> list[pathlib.Path]:
    """Write every figure into out_dir; returns the paths written."""
    folder = pathlib.Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, draw in FIGURES.items():
        draw(folder / name)
        paths.append(folder / name)
    return paths
