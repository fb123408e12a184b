"""How long `./jumpctl jump` takes with the stack up (`jumpctl up`), answered by its daemon
and, with JUMPCTL_NO_DAEMON=1, by a client of its own that discovers the stack, beside a bare
rclpy client process of a bare service in the same run (run by hand after
`source scripts/env.sh`: `python bench_jump_cli.py [--runs 20]`).

Each of RUNS calls is a new process, as a user's is: `jumpctl jump` of a 0.1 m design (about
0.45 s of sim time, some 60 ms of MuJoCo) both ways, and a bare client that starts rclpy, waits
for a bare service (the floor server: an empty ComputeDesign answer) and calls it once.
Interleaved one by one, so that all see the same spells of this shared machine. Prints median
and p90 of each, and of the bare client's three parts (imports and init, discovery, the first
call).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import signal
import statistics
import subprocess
import sys
import time

import common  # noqa: F401 - the domain and discovery range of the benchmarks
from floor_server import FLOOR_SERVICE

from jump_stack_pkg.client import StackClient

ROOT = pathlib.Path(__file__).resolve().parents[1]
JUMP = [str(ROOT / "jumpctl"), "jump", "--jump-rate", "0.92", "--leg-length", "0.1",
        "--mass-rate", "1.9", "--json"]
# The bare client, in a process of its own: the times it spends, as one JSON line.
BARE_CLIENT = f"""
import json, time
t0 = time.perf_counter()
import rclpy
from rclpy.node import Node
from jump_msgs_defs.srv import ComputeDesign
rclpy.init()
node = Node("bench_bare_client")
client = node.create_client(ComputeDesign, {FLOOR_SERVICE!r})
t1 = time.perf_counter()
while not client.service_is_ready():
    rclpy.spin_once(node, timeout_sec=0.01)
t2 = time.perf_counter()
future = client.call_async(ComputeDesign.Request())
rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
t3 = time.perf_counter()
print(json.dumps({{"init": t1 - t0, "discovery": t2 - t1, "call": t3 - t2}}))
"""


def quantiles(seconds: list[float]) -> str:
    ordered = sorted(seconds)
    return (f"median {statistics.median(ordered):.3f} s, "
            f"p90 {ordered[int(0.9 * (len(ordered) - 1))]:.3f} s, "
            f"min {ordered[0]:.3f} s, max {ordered[-1]:.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args()
    floor = subprocess.Popen([sys.executable, str(pathlib.Path(__file__).with_name(
        "floor_server.py"))], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    jumps, direct, bare, parts = [], [], [], {"init": [], "discovery": [], "call": []}
    up = subprocess.Popen([str(ROOT / "jumpctl"), "up"], stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, text=True, start_new_session=True)
    try:
        assert "jump stack up" in up.stdout.readline(), "the stack did not come up"
        with StackClient("bench_jump_cli") as client:
            assert client.stack_ready(30.0), "the stack did not come up"
            for _ in range(args.runs):
                for times, env in ((jumps, os.environ),
                                   (direct, dict(os.environ, JUMPCTL_NO_DAEMON="1"))):
                    t0 = time.perf_counter()
                    run = subprocess.run(JUMP, capture_output=True, text=True, cwd=ROOT,
                                         env=env)
                    times.append(time.perf_counter() - t0)
                    assert run.returncode == 0, run.stderr
                    assert json.loads(run.stdout)["sim"]["status"] == 0
                t0 = time.perf_counter()
                out = subprocess.run([sys.executable, "-c", BARE_CLIENT], capture_output=True,
                                     text=True, check=True)
                bare.append(time.perf_counter() - t0)
                for key, value in json.loads(out.stdout).items():
                    parts[key].append(value)
    finally:
        floor.terminate()
        floor.wait()
        up.send_signal(signal.SIGINT)
        up.wait(timeout=20.0)
    print(f"./jumpctl jump, jumpctl up's daemon, {args.runs} calls: {quantiles(jumps)}")
    print(f"./jumpctl jump, JUMPCTL_NO_DAEMON=1 (its own discovery): {quantiles(direct)}")
    print(f"bare rclpy client process of a bare service: {quantiles(bare)}")
    for key, values in parts.items():
        print(f"  bare client {key}: {quantiles(values)}")
    print(f"jumpctl jump / bare client, medians: "
          f"{statistics.median(jumps) / statistics.median(bare):.2f}")


if __name__ == "__main__":
    main()
