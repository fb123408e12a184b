"""The foot over the design range (l 1 cm to 2 m, m_hat 0.2 / 1.9 / 20, J_hat 0.05 / 0.92 / 3):
for feet of a given stiffness relative to the leg's (k_foot / k_leg) and damping ratio, the
measured stroke and landing loads against their predictions (model.leg_loads, both landing
models), and how far the foot moves the measured h_max from eq. (21), the paper's model having
no foot. `--solved` runs each design with the stiffest foot that keeps its braked landing within
P_buc (ComputeDesign's solve_foot) instead, and gives the measured landing over P_buc."""

import argparse
import dataclasses
import time

from common import robot_of
from jump_design_pkg.errors import Refused
from jump_design_pkg import model
from jump_sim_pkg.core.jump import Landing, SimConfig, Status, run_jump
from sim_accuracy import JUMP_RATES, LEG_LENGTHS, MASS_RATES

RATIOS = (1.0, 0.1, 1.0 / 30.0, 0.01)  # k_foot / k_leg [-]


def relative(measured: float, predicted: float) -> float:
    return measured / predicted - 1.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--zeta", type=float, default=1.0, help="the foot's damping ratio [-]")
    parser.add_argument("--solved", action="store_true", help="the solved foot of each design")
    args = parser.parse_args()
    t0 = time.perf_counter()
    ratios = (None,) if args.solved else RATIOS
    print(f"foot damping ratio {args.zeta:g}; errors [%] measured vs predicted")
    print("| k_foot/k_leg | worst stroke | worst braked landing | worst locked landing | "
          "h_max vs (21): worst, median | designs | steps/design |")
    for ratio in ratios:
        stroke, braked, locked, rise, steps, runs, over = [], [], [], [], 0, 0, []
        for l in LEG_LENGTHS:
            for m_hat in MASS_RATES:
                for j_hat in JUMP_RATES:
                    base = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]
                    c = dataclasses.replace(base.constants, zeta_foot=args.zeta)
                    if args.solved:
                        try:
                            design = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat,
                                                        c=c, solve_foot=True)[0]
                        except Refused:
                            continue  # no foot holds it (the push alone breaks the leg)
                    else:
                        c = dataclasses.replace(c, k_foot=ratio * float(base.k_leg))
                        design = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat,
                                                    c=c)[0]
                    for landing in (Landing.BRAKE, Landing.LOCKED):
                        out = run_jump(robot_of(design),
                                       SimConfig(landing=landing, sample_period=0.0))
                        if out.status != Status.OK:
                            print(f"  {l} m, m_hat {m_hat}, J_hat {j_hat}: {out.message}")
                            continue
                        runs += 1
                        steps += out.steps
                        if landing == Landing.BRAKE:
                            braked.append(relative(out.peak_leg_load_landing,
                                                   float(design.P_land)))
                            stroke.append(relative(out.peak_leg_load_stroke,
                                                   float(design.P_str)))
                            rise.append(relative(out.h_max, float(design.h_max)))
                            over.append(out.peak_leg_load_landing / float(design.P_buc))
                        else:
                            locked.append(relative(out.peak_leg_load_landing,
                                                   float(design.P_land_locked)))

        def worst(values):
            return f"{100.0 * max(values, key=abs):+.3f}" if values else "-"
        median = sorted(rise)[len(rise) // 2] if rise else 0.0
        label = "solved" if ratio is None else f"{ratio:.4g}"
        print(f"| {label} | {worst(stroke)} | {worst(braked)} | {worst(locked)} | "
              f"{worst(rise)}, {100.0 * median:+.3f} | {len(rise)} | "
              f"{steps / max(runs, 1):.0f} |")
        if args.solved and over:
            print(f"measured braked landing / P_buc: {min(over):.4f} .. {max(over):.4f}")
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
