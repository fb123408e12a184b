"""`make demo`: the paper's design example (J = 0.92, m^ = 1.9, Table II) at l = 0.01, 0.1, 1 m,
designed by the design node, jumped by the sim node, judged by the monitor; then the paper's
Fig. 5 by simulation, a sweep of 20 leg lengths on a local Dask cluster."""

from __future__ import annotations

import math
import pathlib
import sys

from jump_stack_pkg.client import StackClient
from jump_sim_pkg.cli.calls import jump_args_of, run_jump_call, stack_for_call

LEG_LENGTHS = (0.01, 0.1, 1.0)  # [m]
FIGURE_DIR = pathlib.Path("out/plots")


def _jump_reports() -> list[dict]:
    """The report of the paper's design example at each of LEG_LENGTHS, from the stack."""
    # every other argument of a jump as jumpctl jump leaves it when not given
    args = jump_args_of({"jump_rate": 0.92, "mass_rate": 1.9, "leg_length": LEG_LENGTHS[0]})
    rows = []
    with StackClient("jump_demo") as client:
        with stack_for_call(client, ("design_node", "sim_node", "monitor_node"),
                            client.stack_ready):
            for l in LEG_LENGTHS:
                args.leg_length = l
                _, report = run_jump_call(client, args)
                rows.append(report)
    return rows


def _print_jump_table(rows: list[dict]) -> bool:
    """Print the predicted beside the simulated jumps; whether every verdict passed."""
    header = (f"{'l [m]':>6} {'M [kg]':>11} {'d [m]':>11} {'F [N]':>11} {'F^':>6} "
              f"{'h_max pred [m]':>14} {'h_max sim [m]':>14} {'error':>8} "
              f"{'margin stroke':>13} {'margin landing':>14}  verdict")
    print("Two-mass jumping robot, paper design example: J = 0.92, m^ = 1.9, Table II constants")
    print(header)
    print("-" * len(header))
    all_passed = True
    for report in rows:
        d, s, v = report["design"], report["sim"], report["verdict"]
        all_passed &= bool(v["passed"])
        print(f"{d['l']:>6g} {d['M']:>11.4g} {d['d']:>11.4g} {d['F']:>11.4g} {d['F_hat']:>6.3f} "
              f"{d['h_max']:>14.6g} {s['h_max']:>14.6g} {100 * v['h_max_rel_error']:>+7.3f}% "
              f"{s['leg_load_margin_stroke']:>13.3g} {s['leg_load_margin_landing']:>14.3g}  "
              f"{'PASS' if v['passed'] else 'FAIL'}")
    print("margin = P_buc / peak measured leg load (> 1: the leg holds). Landing: stroke used as "
          "shock absorber (brake), ground contact and end stop at the leg's stiffness E*A/l.")
    print("The paper's E = 6.9e11 N/m^2 is Table II as printed; the landing loads show a leg "
          "sized for k_loa*m_b*g alone does not survive a rigid-ground landing.")
    return all_passed


def _print_strict_sizing() -> None:
    """Print the strict sizing beside the paper's at each leg length (the design library)."""
    from jump_design_pkg import model
    print("Strict sizing (the smallest leg whose P_buc covers k_saf = 1 times the design, stroke "
          "and braked landing loads) beside the paper's, from the design library:")
    for l in LEG_LENGTHS:
        paper = model.solve_design(l, jump_rate=0.92, mass_rate=1.9)[0]
        strict = model.solve_design(l, jump_rate=0.92, mass_rate=1.9, sizing="strict")[0]
        print(f"  l = {l:g} m: " + "; ".join(
            f"{design.sizing} M {float(design.M):.4g} kg, d {float(design.d):.4g} m, "
            f"F {float(design.F):.4g} N, margins design {float(design.margin_design):.3g} "
            f"stroke {float(design.margin_stroke):.3g} landing "
            f"{float(design.margin_landing):.3g}" for design in (paper, strict)))
    print("  (the landing binds: on rigid ground a leg that survives it is 7-22 times thicker; "
          "the robot keeps its J^ and F^ and grows)")


def _print_footed_landings() -> None:
    """Print the paper's leg on the stiffest foot it needs, its landing predicted and
    simulated, at each leg length."""
    from jump_design_pkg import model
    print("Or the paper's leg on a foot: the stiffest pad that keeps the braked landing within "
          "P_buc (--solve-foot), and its landing simulated:")
    from jump_sim_pkg.core.jump import Landing, SimConfig, run_jump
    from jump_sim_pkg.core.robot import RobotSpec
    for l in LEG_LENGTHS:
        footed = model.solve_design(l, jump_rate=0.92, mass_rate=1.9, solve_foot=True)[0]
        out = run_jump(RobotSpec.of_design(footed), SimConfig(landing=Landing.BRAKE,
                                                              sample_period=0.0))
        k_foot = footed.constants.k_foot
        print(f"  l = {l:g} m: k_foot {k_foot:.4g} N/m ({k_foot / float(footed.k_leg):.3g} k_leg),"
              f" predicted landing {float(footed.P_land):.4g} N = "
              f"{float(footed.P_land / footed.P_buc):.4f} P_buc; simulated "
              f"{out.peak_leg_load_landing:.4g} N = "
              f"{out.peak_leg_load_landing / float(footed.P_buc):.4f} P_buc, h_max "
              f"{100 * (out.h_max / float(footed.h_max) - 1):+.2f} % against (21)")


def _print_figure_5() -> bool:
    """Write the paper's Fig. 5 by simulation and print its summary; whether no row failed."""
    from jump_sim_pkg.core.sweep import summary
    from jump_sim_pkg.core.sweep_figures import write_figure
    path, fig_rows = write_figure(5, FIGURE_DIR)
    fig = summary(fig_rows, 0.0)
    print(f"Fig. 5 by simulation: {fig['rows']} leg lengths from 0.01 to 1 m, {fig['passed']} "
          f"passed, worst |h_max error| {100 * fig['worst_abs_h_max_rel_error']:.4f} %: "
          f"{path.resolve()}")
    return fig["failed"] == 0


def _print_motors() -> bool:
    """Print, at each leg length, the catalog motor and ratio that come closest to the paper's
    J^, and write the gear-ratio study and the constant-W/kg families (simulated)."""
    from jump_design_pkg import model
    from jump_design_pkg.catalog import catalog
    from jump_design_pkg.drive import closest_motor
    from jump_sim_pkg.core.motor_figures import write_motor_figures
    print("A real actuator: the catalog motor and ratio closest to J = 0.92 at each leg length "
          "(the ratio below N* that reaches it, or N* where none does; the lightest that "
          "reaches it):")
    motors = {name: entry.motor for name, entry in catalog().items()}
    for l in LEG_LENGTHS:
        design = model.solve_design(l, jump_rate=0.92, mass_rate=1.9)[0]
        name, drive = closest_motor(design, motors, 0.92)
        print(f"  l = {l:g} m: {name} at N = {drive.ratio:.4g} rad/m (N* {drive.ratio_optimal:.4g})"
              f" reaches J^ = {drive.jump.J_hat:.4g}; the design needs "
              f"{float(design.specific_power):.4g} W/kg of its m_act {float(design.m_act):.3g} kg,"
              f" the motor has {float(drive.motor.specific_power()):.4g} W/kg and weighs "
              f"{float(drive.motor.mass):.3g} kg ({drive.mass_share:.3g} m_act)")
    all_ran = True
    for path, points in write_motor_figures(FIGURE_DIR).items():
        errors = [abs(p["simulated"] / p["predicted"] - 1.0) for p in points]
        ran = all(math.isfinite(e) for e in errors)  # NaN: a point the sim did not run
        all_ran &= ran
        worst = f"{100 * max(errors):.4f} %" if ran else "not all of them ran"
        print(f"  {len(points)} motor-driven jumps against their prediction, worst |error| "
              f"{worst}: {path.resolve()}")
    return all_ran


def main(argv=None) -> int:
    """Run the demo; 0 when every jump and every row of Fig. 5 passed, else 1."""
    all_passed = _print_jump_table(_jump_reports())
    _print_strict_sizing()
    _print_footed_landings()
    all_passed &= _print_motors()
    all_passed &= _print_figure_5()
    return 0 if all_passed else 1


if __name__ == "__main__":
    sys.exit(main())
