"""A process that subscribes to /jump/state and /joint_states (sensor QoS) for SECONDS and
never takes a message: each stream then has one matched reader, so the sim node's publishers
really deliver, while this process stays idle and does not compete for the CPU."""

import sys
import time

import common  # noqa: F401  (domain and discovery range)
import rclpy
from jump_design_pkg.qos import SENSOR_STATE
from jump_msgs_defs.msg import JumpState
from sensor_msgs.msg import JointState


def main() -> None:
    rclpy.init()
    node = rclpy.create_node("bench_state_listener")
    node.create_subscription(JumpState, "/jump/state", lambda msg: None, SENSOR_STATE)
    node.create_subscription(JointState, "/joint_states", lambda msg: None, SENSOR_STATE)
    print("subscribed", flush=True)
    time.sleep(float(sys.argv[1]))  # never spun: DDS delivers, nothing is taken
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
