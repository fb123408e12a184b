"""Shared helpers of the benchmarks: a running stack in this process's ROS domain, and the
robot of a library design."""

import os
import statistics

from jump_design_pkg import model
from jump_sim_pkg.core.robot import RobotSpec

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", "77")


def summary(seconds: list[float]) -> str:
    ordered = sorted(seconds)
    p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]
    return (f"n = {len(ordered)}, median {1e3 * statistics.median(ordered):.3f} ms, "
            f"p99 {1e3 * p99:.3f} ms, min {1e3 * ordered[0]:.3f} ms")


def robot_of(design: model.Design) -> RobotSpec:
    """The physical robot of a design from the library (jump_design_pkg.model), SI units."""
    return RobotSpec.of_design(design)
