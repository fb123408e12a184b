"""A ComputeDesign server whose first answer comes late (1.5 s), for the client's resend test.

Answers every request with success = true and the number of requests seen so far in message.
"""

import sys
import time

from rclpy.node import Node

from jump_stack_pkg.runtime import run_node
from jump_msgs_defs.srv import ComputeDesign

FIRST_ANSWER_DELAY = 1.5  # [s], more than DesignClient's RESEND_AFTER


def make_server() -> Node:
    node = Node("late_first_answer_server")
    seen = []

    def answer(request: ComputeDesign.Request, response: ComputeDesign.Response):
        seen.append(request)
        if len(seen) == 1:
            time.sleep(FIRST_ANSWER_DELAY)  # blocks this single-threaded server on purpose
        response.success = True
        response.message = str(len(seen))
        return response

    node.create_service(ComputeDesign, sys.argv[1], answer)
    return node


if __name__ == "__main__":
    run_node(make_server)
