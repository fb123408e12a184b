"""A ComputeDesign server that answers with the empty response: the rclpy + DDS floor of one
round trip of this service type, for bench_design_service.py. Not part of the stack."""

import rclpy
from rclpy.node import Node

from jump_msgs_defs.srv import ComputeDesign

FLOOR_SERVICE = "/bench/compute_design_floor"


def main() -> None:
    rclpy.init()
    node = Node("bench_floor_server")
    node.create_service(ComputeDesign, FLOOR_SERVICE, lambda request, response: response)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
