"""A closed client leaves nothing of its own behind in the ROS graph (real rclpy and DDS)."""

from conftest import wait_until

from jump_stack_pkg.client import StackClient


def test_a_closed_client_leaves_the_graph_at_once_not_when_the_garbage_collector_comes():
    # A node's action clients outlive Node.destroy_node() until the garbage collector takes
    # them, and the node stays in the graph with them; collected in another client's thread,
    # their endpoints' deletion once deadlocked a process of several clients. close() destroys
    # them itself: the node is gone while the Python objects are still referenced here.
    watcher = StackClient("graph_watcher")
    try:
        closing = StackClient("closing_client")  # its SimulateJump action client made with it

        def seen() -> bool:
            return "closing_client" in watcher.node.get_node_names()

        assert wait_until(seen)
        closing.close()
        assert wait_until(lambda: not seen())  # `closing` still referenced: not the collector
    finally:
        watcher.close()
