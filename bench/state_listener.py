"""A process that subscribes to the sim node's streams (with their publishers' QoS) for
SECONDS and never takes a message: each stream then has one matched reader, so the sim node's
publishers really deliver, while this process stays idle and does not compete for the CPU.

    python state_listener.py SECONDS [TOPIC ...]   (default: every stream below)
"""

import sys
import time

import common  # noqa: F401  (domain and discovery range)
import rclpy
from jump_stack_pkg import wire
from jump_msgs_defs.msg import JumpState, JumpTrajectory
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

STREAMS = {wire.STATE_TOPIC: (JumpState, wire.STATE_QOS),
           wire.JOINT_STATES_TOPIC: (JointState, wire.JOINT_STATES_QOS),
           wire.CLOCK_TOPIC: (Clock, wire.CLOCK_QOS),
           wire.TRAJECTORY_TOPIC: (JumpTrajectory, wire.TRAJECTORY_QOS)}


def main() -> None:
    seconds, topics = float(sys.argv[1]), sys.argv[2:] or list(STREAMS)
    rclpy.init()
    node = rclpy.create_node("bench_state_listener")
    for topic in topics:
        msg_type, qos = STREAMS[topic]
        node.create_subscription(msg_type, topic, lambda msg: None, qos)
    print("subscribed", flush=True)
    time.sleep(seconds)  # never spun: DDS delivers, nothing is taken
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
