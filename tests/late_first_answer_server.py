"""A ComputeDesign server whose first answer comes late (1.5 s), for the client's resend test.

Answers every request with success = true and the number of requests seen so far in message.
"""

import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from jump_msgs_defs.srv import ComputeDesign

FIRST_ANSWER_DELAY = 1.5  # [s], more than DesignClient's RESEND_AFTER


def main() -> None:
    rclpy.init()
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
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
