"""Design service round trip from another process: median, p99, sustained calls/s."""

import subprocess
import time

from common import summary

from jump_design_pkg.client import DesignClient
from jump_msgs_defs.srv import ComputeDesign
from jump_sim_pkg.stack import Stack

CALLS = 3000
WARMUP = 200


def main() -> None:
    with Stack(nodes=("design_node",), log_file=subprocess.DEVNULL):
        with DesignClient("bench_design") as client:
            assert client.wait_for_service(20.0)
            request = ComputeDesign.Request(jump_rate=0.92, leg_length=1.0, mass_rate=1.9)
            for _ in range(WARMUP):
                assert client.design(request).success
            times = []
            start = time.perf_counter()
            for _ in range(CALLS):
                t0 = time.perf_counter()
                response = client.design(request)
                times.append(time.perf_counter() - t0)
                assert response.success
            elapsed = time.perf_counter() - start
            print(f"design service round trip (given m^): {summary(times)}; "
                  f"{CALLS / elapsed:.0f} calls/s sustained")
            request = ComputeDesign.Request(jump_rate=0.92, leg_length=1.0)
            times = []
            for _ in range(1000):
                t0 = time.perf_counter()
                assert client.design(request).success
                times.append(time.perf_counter() - t0)
            print(f"design service round trip (optimal m^, cached): {summary(times)}")


if __name__ == "__main__":
    main()
