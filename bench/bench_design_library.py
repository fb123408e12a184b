"""Library throughput: a sweep of 10^6 designs, and of 10^4 optimal mass rates."""

import time

import numpy as np

from jump_design_pkg import model
def best_of(fn, repeat=5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    rng = np.random.default_rng(1)
    n = 1_000_000
    j, m, l = rng.uniform(0.05, 3, n), rng.uniform(0.2, 20, n), rng.uniform(0.01, 2, n)
    t = best_of(lambda: model.design_for_jump_rate(j, m, l))
    print(f"design_for_jump_rate over {n} designs: {t * 1e3:.1f} ms ({n / t / 1e6:.1f} M designs/s)")
    t = best_of(lambda: model.optimal_mass_rate_min_force(j[:10_000]), repeat=3)
    print(f"optimal_mass_rate_min_force over 10^4 jump rates: {t * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
