"""A ComputeDesign server that answers with the empty response: the rclpy + DDS floor of one
round trip of this service type, for bench_design_service.py. Not part of the stack."""

from rclpy.node import Node

from jump_stack_pkg.runtime import run_node
from jump_msgs_defs.srv import ComputeDesign

FLOOR_SERVICE = "/bench/compute_design_floor"


def make_floor_server() -> Node:
    node = Node("bench_floor_server")
    node.create_service(ComputeDesign, FLOOR_SERVICE, lambda request, response: response)
    return node


if __name__ == "__main__":
    run_node(make_floor_server)
