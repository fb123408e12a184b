"""The landing load over the design range (as sim_accuracy.py: l from 1 cm to 2 m, m_hat 0.2 /
1.9 / 20, J_hat 0.05 / 0.92 / 3), both landing models: its ratio to P_buc, and how much it and
the touchdown time move when the free-flight (RK4) step is FINER times shorter than the
default. The flight is ballistic, so neither should move. `--timestep` shortens the fine
(Euler) step FINER_EULER times instead: the convergence of the impact itself."""

import argparse
import time

from common import robot_of
from jump_design_pkg import model
from jump_sim_pkg.core.jump import Landing, SimConfig, Status, run_jump
from sim_accuracy import JUMP_RATES, LEG_LENGTHS, MASS_RATES

FINER = 30  # [-]
FINER_EULER = 2  # [-]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--timestep", action="store_true",
                        help=f"compare with a {FINER_EULER}x finer Euler step instead")
    args = parser.parse_args()
    t0 = time.perf_counter()
    which = (f"an Euler step {FINER_EULER}x" if args.timestep else f"a flight step {FINER}x")
    print(f"landing load / P_buc, and its change [%] with {which} finer")
    worst_load, worst_touchdown = 0.0, 0.0
    for landing in (Landing.BRAKE, Landing.LOCKED):
        print(f"{landing.name.lower()}: | l [m] | m_hat | " + " | ".join(
            f"J = {j:g}" for j in JUMP_RATES) + " |")
        for l in LEG_LENGTHS:
            for m_hat in MASS_RATES:
                cells = []
                for j_hat in JUMP_RATES:
                    design = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]
                    robot = robot_of(design)
                    out = run_jump(robot, SimConfig(landing=landing, sample_period=0.0))
                    finer = (dict(timestep=out.timestep / FINER_EULER,
                                  flight_timestep=out.flight_timestep) if args.timestep
                             else dict(flight_timestep=out.flight_timestep / FINER))
                    fine = run_jump(robot, SimConfig(landing=landing, sample_period=0.0,
                                                     **finer))
                    if out.status != Status.OK or fine.status != Status.OK:
                        cells.append(f"{out.status.name}/{fine.status.name}")
                        continue
                    change = 100.0 * (out.peak_leg_load_landing / fine.peak_leg_load_landing - 1)
                    worst_load = max(worst_load, abs(change))
                    touchdown_steps = abs(out.t_touchdown - fine.t_touchdown) / out.timestep
                    worst_touchdown = max(worst_touchdown, touchdown_steps)
                    ratio = out.peak_leg_load_landing / float(design.P_buc)
                    cells.append(f"{ratio:.3g} ({change:+.2g})")
                print(f"| {l:g} | {m_hat:g} | " + " | ".join(cells) + " |")
    print(f"worst change of the landing load {worst_load:.2g} %, of the touchdown time "
          f"{worst_touchdown:.2g} fine steps; {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
