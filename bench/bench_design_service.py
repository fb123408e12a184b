"""Design service round trip from another process: median, p99, sustained calls/s.

In the same run, as baselines: the same client against a server that answers ComputeDesign
with an empty response (floor_server.py: what rclpy and DDS cost for this type with no work
done), and the design node called through a client that spins in a background thread (the
StackClient's way).
"""

import signal
import statistics
import subprocess
import sys
import time

from common import summary

from jump_stack_pkg.client import DesignClient
from jump_msgs_defs.srv import ComputeDesign
from jump_sim_pkg.ros.stack import Stack

from floor_server import FLOOR_SERVICE

CALLS = 3000
ROUNDS = 5  # the design node and the floor take turns, CALLS // ROUNDS calls a turn
WARMUP = 200


def measure(client: DesignClient, request: ComputeDesign.Request, calls: int = CALLS,
            expect_success: bool = True) -> tuple[list[float], float]:
    """Round-trip times [s] of `calls` sequential calls, and the calls per second sustained."""
    for _ in range(WARMUP):
        assert client.design(request) is not None
    times = []
    start = time.perf_counter()
    for _ in range(calls):
        t0 = time.perf_counter()
        response = client.design(request)
        times.append(time.perf_counter() - t0)
        assert response is not None and response.success == expect_success, response
    return times, calls / (time.perf_counter() - start)


def interleaved(node: DesignClient, floor: DesignClient, request: ComputeDesign.Request
                ) -> tuple[list[float], float, list[float], float]:
    """measure() of the node and of the floor in turns, so that the machine's slow and quick
    spells fall on both alike: (node times, node calls/s, floor times, floor calls/s)."""
    node_times, floor_times, node_busy, floor_busy = [], [], 0.0, 0.0
    for _ in range(ROUNDS):
        for client, times, expect in ((node, node_times, True), (floor, floor_times, False)):
            t, rate = measure(client, request, CALLS // ROUNDS, expect)
            times.extend(t)
            if client is node:
                node_busy += len(t) / rate
            else:
                floor_busy += len(t) / rate
    return node_times, len(node_times) / node_busy, floor_times, len(floor_times) / floor_busy


def main() -> None:
    given = ComputeDesign.Request(jump_rate=0.92, leg_length=1.0, mass_rate=1.9)
    optimal = ComputeDesign.Request(jump_rate=0.92, leg_length=1.0)
    floor = subprocess.Popen([sys.executable, "floor_server.py"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        with Stack(nodes=("design_node",), log_file=subprocess.DEVNULL):
            with DesignClient("bench_design") as client, \
                    DesignClient("bench_floor", service=FLOOR_SERVICE) as floor_client:
                assert client.wait_for_service(20.0) and floor_client.wait_for_service(20.0)
                times, rate, floor_times, floor_rate = interleaved(client, floor_client, given)
                print(f"design node, given m^:            {summary(times)}; {rate:.0f} calls/s")
                print(f"floor (empty response):           {summary(floor_times)}; "
                      f"{floor_rate:.0f} calls/s")
                print(f"  (in {ROUNDS} turns each; node median / floor median "
                      f"{statistics.median(times) / statistics.median(floor_times):.2f})")
                times, rate = measure(client, optimal, 1000)
                print(f"design node, optimal m^ (cached): {summary(times)}; {rate:.0f} calls/s")
            with DesignClient("bench_thread", background=True) as client:
                assert client.wait_for_service(20.0)
                thread_times, rate = measure(client, given)
                print(f"design node, background-thread client: {summary(thread_times)}; "
                      f"{rate:.0f} calls/s")
    finally:
        floor.send_signal(signal.SIGINT)
        floor.wait(timeout=5.0)


if __name__ == "__main__":
    main()
