"""Soak: 10,000 design calls and 300 jumps against one stack, run by hand.

Prints p50/p99 of the first and the last thousand design calls (and of the first and last
hundred jumps, round trip of `StackClient.simulate`), and every node's resident memory (VmRSS)
before, in the middle and after: a latency that grows or a memory that climbs over the run is
a leak. Ratios are of the last block to the first, in the same run.
"""

import argparse
import pathlib
import statistics
import subprocess
import time

import common  # noqa: F401  (domain and discovery range)
from jump_msgs_defs.msg import SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_stack_pkg.client import StackClient
from jump_sim_pkg.ros.stack import Stack

REQUEST = ComputeDesign.Request(jump_rate=0.92, leg_length=0.1, mass_rate=1.9)
SETTINGS = SimSettings(landing_mode=SimSettings.LANDING_BRAKE)


def rss_mib(stack: Stack) -> dict[str, float]:
    """Each node's resident set size [MiB], from /proc."""
    sizes = {}
    for name, process in stack.processes.items():
        for line in pathlib.Path(f"/proc/{process.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                sizes[name] = int(line.split()[1]) / 1024.0
    return sizes


def percentiles(seconds: list[float]) -> str:
    ordered = sorted(seconds)
    p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]
    return f"p50 {1e3 * statistics.median(ordered):.3f} ms, p99 {1e3 * p99:.3f} ms"


def timed(call, count: int) -> list[float]:
    spent = []
    for _ in range(count):
        t0 = time.perf_counter()
        call()
        spent.append(time.perf_counter() - t0)
    return spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=10000)
    parser.add_argument("--jumps", type=int, default=300)
    args = parser.parse_args()
    block_d, block_j = min(1000, args.designs // 2), min(100, args.jumps // 2)
    with Stack(params={"sim_node": {"publish_rate": 100.0}}, log_file=subprocess.DEVNULL) as stack:
        with StackClient("soak") as client:
            assert client.stack_ready(30.0), "the stack did not come up"
            client.design(REQUEST)  # discovery and first-answer costs out of the figures
            before = rss_mib(stack)

            def one_design():
                assert client.design(REQUEST).success

            designs = timed(one_design, args.designs)
            middle = rss_mib(stack)
            design = client.design(REQUEST).design

            samples = []  # (jumps done, the sim node's RSS [MiB])

            def one_jump():
                result = client.simulate(design, SETTINGS, timeout_sec=60.0)
                assert result is not None and result.success, client.last_failure
                if len(samples) == 0 or (len(samples) * args.jumps) // 10 <= jump_count[0]:
                    samples.append((jump_count[0], rss_mib(stack)["sim_node"]))
                jump_count[0] += 1

            jump_count = [0]
            jumps = timed(one_jump, args.jumps)
            after = rss_mib(stack)
    print(f"design calls ({args.designs}): first {block_d}: {percentiles(designs[:block_d])}; "
          f"last {block_d}: {percentiles(designs[-block_d:])}; p50 ratio last/first "
          f"{statistics.median(designs[-block_d:]) / statistics.median(designs[:block_d]):.3f}")
    print(f"jumps ({args.jumps}, l = 0.1 m, braked landing): first {block_j}: "
          f"{percentiles(jumps[:block_j])}; last {block_j}: {percentiles(jumps[-block_j:])}; "
          f"p50 ratio last/first "
          f"{statistics.median(jumps[-block_j:]) / statistics.median(jumps[:block_j]):.3f}")
    print("sim_node RSS [MiB] over the jumps: " + ", ".join(
        f"{done}: {size:.1f}" for done, size in samples) + f", {args.jumps}: {after['sim_node']:.1f}")
    for name in before:
        print(f"{name}: RSS {before[name]:.1f} MiB before, {middle[name]:.1f} after the designs, "
              f"{after[name]:.1f} after the jumps ({after[name] - before[name]:+.1f} MiB)")


if __name__ == "__main__":
    main()
