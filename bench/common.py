"""Shared helpers of the benchmarks: a running stack in this process's ROS domain."""

import os
import statistics

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", "77")


def summary(seconds: list[float]) -> str:
    ordered = sorted(seconds)
    p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]
    return (f"n = {len(ordered)}, median {1e3 * statistics.median(ordered):.3f} ms, "
            f"p99 {1e3 * p99:.3f} ms, min {1e3 * ordered[0]:.3f} ms")
