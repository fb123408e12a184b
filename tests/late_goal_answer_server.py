"""A SimulateSweep action server that answers each goal request late (GOAL_ANSWER_DELAY, more
than the stack client waits) and accepts it then, as a busy sweep node might: for the test
that a goal its client gave up on is cancelled, not run for nobody. It says `cancelled` on
stdout once a goal it accepted was cancelled; a probe goal (PROBE_WORKERS) it refuses at once. Run in the namespace given as its argument."""

import sys
import time

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from jump_msgs_defs.action import SimulateSweep
from jump_stack_pkg.client import GOAL_ANSWER_WAIT
from jump_stack_pkg.runtime import run_node
from jump_stack_pkg.wire import SWEEP_ACTION

GOAL_ANSWER_DELAY = GOAL_ANSWER_WAIT + 2.0  # [s]
# A goal asking for this many workers is answered at once, refused: a test sends it until it
# is answered, so that the late answer is not lost to discovery still under way.
PROBE_WORKERS = 999


def make_server() -> Node:
    node = Node("late_goal_answer_server", namespace=sys.argv[1])

    def on_goal(request: SimulateSweep.Goal) -> GoalResponse:
        if request.workers == PROBE_WORKERS:  # a probe: both ways are matched once answered
            return GoalResponse.REJECT
        time.sleep(GOAL_ANSWER_DELAY)  # late on purpose (a reentrant group: others go on)
        return GoalResponse.ACCEPT

    def on_cancel(_handle) -> CancelResponse:
        return CancelResponse.ACCEPT

    def execute(handle) -> SimulateSweep.Result:
        while not handle.is_cancel_requested:
            time.sleep(0.05)
        handle.canceled()
        print("cancelled", flush=True)
        return SimulateSweep.Result(success=False, message="cancelled")

    node.server = ActionServer(node, SimulateSweep, SWEEP_ACTION, execute,
                               goal_callback=on_goal, cancel_callback=on_cancel,
                               callback_group=ReentrantCallbackGroup())
    return node


if __name__ == "__main__":
    run_node(make_server, make_executor=MultiThreadedExecutor)
