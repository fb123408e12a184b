"""The simulated h_max against the prediction (21) over the design range, as in the closing
notes: l from 1 cm to 2 m, m_hat 0.2 / 1.9 / 20, J_hat 0.05 / 0.92 / 3 (landing not simulated),
and the MuJoCo steps and wall time of all runs together. `--landing` runs the braked landing
as well."""

import argparse
import time

from common import robot_of
from jump_design_pkg import model
from jump_sim_pkg.core.jump import Landing, SimConfig, Status, run_jump

LEG_LENGTHS = (0.01, 0.1, 1.0, 2.0)  # [m]
MASS_RATES = (0.2, 1.9, 20.0)  # [-]
JUMP_RATES = (0.05, 0.92, 3.0)  # [-]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--landing", action="store_true", help="simulate the braked landing")
    args = parser.parse_args()
    config = SimConfig(landing=Landing.BRAKE if args.landing else Landing.NONE,
                       sample_period=0.0)
    worst, steps, t0 = 0.0, 0, time.perf_counter()
    print("h_max error [%], m_hat 0.2 / 1.9 / 20")
    print("| l [m] | " + " | ".join(f"J = {j:g}" for j in JUMP_RATES) + " |")
    for l in LEG_LENGTHS:
        cells = []
        for j_hat in JUMP_RATES:
            errors = []
            for m_hat in MASS_RATES:
                design = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]
                out = run_jump(robot_of(design), config)
                if out.status != Status.OK:
                    errors.append(out.status.name)
                    continue
                error = 100.0 * (out.h_max / float(design.h_max) - 1.0)
                worst = max(worst, abs(error))
                steps += out.steps
                errors.append(f"{error:+.4f}")
            cells.append(" / ".join(errors))
        print(f"| {l:g} | " + " | ".join(cells) + " |")
    print(f"worst |error| {worst:.4f} %; {steps} steps in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
