"""What reliable /joint_states costs the sim node: a jump's JointState messages published
reliable (as the stack does, wire.JOINT_STATES_QOS, to a default-QoS reader) against best
effort (to a best-effort reader), each reader idle in another process so that DDS really
delivers; beside the core run of the same jump and the bare mj_step loop of its schedule (the
three-wings issue's baseline), in one run.

    python bench_joint_states.py            (the measurement)
    python bench_joint_states.py listen S   (the readers' process, for S seconds)

The rounds take turns (reliable, best effort, core, bare), so that all meet the same quick and
slow spells of a shared machine; each figure is the best of REPEAT.
"""

import statistics
import subprocess
import sys
import time

import common  # noqa: F401  (domain and discovery range)
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from bench_sim import bare_loop, robot
from jump_stack_pkg.wire import JOINT_STATES_QOS
from jump_sim_pkg.core.jump import SimConfig, run_jump
from jump_sim_pkg.ros.control_link import JOINT_NAMES, joint_state
from jump_sim_pkg.ros import convert

REPEAT = 10
RELIABLE, BEST_EFFORT = "bench/joint_states_reliable", "bench/joint_states_best_effort"
BEST_EFFORT_QOS = QoSProfile(depth=JOINT_STATES_QOS.depth,
                             reliability=ReliabilityPolicy.BEST_EFFORT)
RATES = (100.0, 1000.0)  # [Hz] publish_rate's default, and a fast one


def listen(seconds: float) -> None:
    rclpy.init()
    node = rclpy.create_node("bench_joint_states_listener")
    node.create_subscription(JointState, RELIABLE, lambda msg: None, QoSProfile(depth=10))
    node.create_subscription(JointState, BEST_EFFORT, lambda msg: None, BEST_EFFORT_QOS)
    print("subscribed", flush=True)
    time.sleep(seconds)  # never spun: DDS delivers, nothing is taken
    rclpy.try_shutdown()


def publish_all(publisher, samples) -> float:
    msg = JointState(name=list(JOINT_NAMES))
    t0 = time.perf_counter()
    for sample in samples:
        publisher.publish(joint_state(sample, convert.stamp(sample.time), msg))
    return time.perf_counter() - t0


def main() -> None:
    readers = subprocess.Popen([sys.executable, __file__, "listen", "300"],
                               stdout=subprocess.PIPE, text=True)
    assert readers.stdout.readline().strip() == "subscribed"
    rclpy.init()
    node = rclpy.create_node("bench_joint_states")
    publishers = {"reliable": node.create_publisher(JointState, RELIABLE, JOINT_STATES_QOS),
                  "best effort": node.create_publisher(JointState, BEST_EFFORT,
                                                       BEST_EFFORT_QOS)}
    deadline = time.monotonic() + 30.0
    while any(p.get_subscription_count() == 0 for p in publishers.values()):
        assert time.monotonic() < deadline, "the readers were not matched"
        time.sleep(0.05)
    print(f"the 1 m jump's /joint_states (best of {REPEAT}, in turns), against the bare "
          "mj_step loop of its schedule")
    for rate in RATES:
        samples = []
        config = SimConfig(sample_period=1.0 / rate)
        times = {"reliable": [], "best effort": [], "core": [], "bare": []}
        for _ in range(REPEAT):
            samples.clear()
            out = run_jump(robot(), config, on_sample=samples.append)
            times["core"].append(out.wall_time)
            times["bare"].append(bare_loop(out.steps, out.flight_steps, out.flight_timestep))
            for label, publisher in publishers.items():
                times[label].append(publish_all(publisher, samples))
        best = {label: min(values) for label, values in times.items()}
        extra = best["reliable"] - best["best effort"]
        print(f"  at {rate:6.0f} Hz ({len(samples)} messages): reliable "
              f"{best['reliable'] * 1e3:.2f} ms, best effort {best['best effort'] * 1e3:.2f} ms "
              f"(median {statistics.median(times['reliable']) * 1e3:.2f} / "
              f"{statistics.median(times['best effort']) * 1e3:.2f}); reliable adds "
              f"{extra * 1e3:+.2f} ms, {extra / best['bare']:+.3f} of the bare loop's "
              f"{best['bare'] * 1e3:.1f} ms (core run {best['core'] * 1e3:.1f} ms, ratio "
              f"{best['core'] / best['bare']:.2f})")
    readers.kill()
    readers.wait()
    rclpy.try_shutdown()


if __name__ == "__main__":
    if sys.argv[1:2] == ["listen"]:
        listen(float(sys.argv[2]))
    else:
        main()
