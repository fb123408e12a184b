"""A process that subscribes to the sim node's state streams (sensor QoS) for SECONDS and never
takes a message: each stream then has one matched reader, so the sim node's publishers really
deliver, while this process stays idle and does not compete for the CPU.

    python state_listener.py SECONDS [TOPIC ...]   (default: /jump/state /joint_states)
"""

import sys
import time

import common  # noqa: F401  (domain and discovery range)
import rclpy
from jump_design_pkg.qos import SENSOR_STATE
from jump_msgs_defs.msg import JumpState
from sensor_msgs.msg import JointState

STREAMS = {"/jump/state": JumpState, "/joint_states": JointState}


def main() -> None:
    seconds, topics = float(sys.argv[1]), sys.argv[2:] or list(STREAMS)
    rclpy.init()
    node = rclpy.create_node("bench_state_listener")
    for topic in topics:
        node.create_subscription(STREAMS[topic], topic, lambda msg: None, SENSOR_STATE)
    print("subscribed", flush=True)
    time.sleep(seconds)  # never spun: DDS delivers, nothing is taken
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
