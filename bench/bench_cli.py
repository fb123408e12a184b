"""How long `./jumpctl design` takes with no stack up, beside a bare interpreter start in the
same run: RUNS calls each, median and p90 of the wall time, and what the wrapper costs
(setup's fast path and env.sh) apart from the Python work."""

import pathlib
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
RUNS = 15
DESIGN = [str(ROOT / "jumpctl"), "design", "--jump-rate", "0.92", "--leg-length", "0.1"]


def timed(command: list[str]) -> list[float]:
    spent = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        spent.append(time.perf_counter() - t0)
    return spent


def line(name: str, seconds: list[float]) -> str:
    ordered = sorted(seconds)
    return (f"{name}: median {statistics.median(ordered):.3f} s, "
            f"p90 {ordered[int(0.9 * (len(ordered) - 1))]:.3f} s")


def main() -> None:
    bare = timed([sys.executable, "-c", "pass"])
    wrapper = timed(["bash", "-c", "scripts/setup.sh && source scripts/env.sh"])
    design = timed(DESIGN)
    print(line("bare interpreter", bare))
    print(line("jumpctl wrapper (setup fast path + env.sh)", wrapper))
    print(line("./jumpctl design (in process)", design))
    print(f"design / bare interpreter: {statistics.median(design) / statistics.median(bare):.1f}")


if __name__ == "__main__":
    main()
