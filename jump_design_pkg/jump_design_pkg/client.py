"""Client side of the stack for scripts: a private rclpy context spun in a background thread.

Callers block on futures from their own thread while the executor thread does the ROS work, so
no callback ever spins and nothing waits on `spin_until_future_complete` (see style.md).
"""

from __future__ import annotations

import threading
from typing import Optional

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future

from jump_msgs_defs.srv import ComputeDesign

from jump_design_pkg.design_node import DESIGN_SERVICE


def wait_for(future: Future, timeout_sec: float) -> bool:
    """Block the calling (non-executor) thread until the future is done or timeout; True if done."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    return done.wait(timeout_sec) or future.done()


class RosClient:
    """A node in its own context with an executor thread; close() destroys everything it made."""

    def __init__(self, name: str) -> None:
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = Node(name, context=self.context)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name=f"{name}-executor", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:  # noqa: BLE001 - the context was shut down under us while closing
            if self.context.ok():
                raise

    def close(self) -> None:
        """Stop the executor thread, destroy the node and shut the context down."""
        self.context.try_shutdown()
        self._thread.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=0.5)
        self.node.destroy_node()

    def nodes_seen(self, names) -> list[str]:
        """Which of the given node names the ROS graph shows now."""
        return sorted(set(names) & set(self.node.get_node_names()))

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class DesignClient(RosClient):
    """Calls the design service: `design(request)` returns the response or None on timeout."""

    def __init__(self, name: str = "design_client") -> None:
        super().__init__(name)
        self._client = self.node.create_client(ComputeDesign, DESIGN_SERVICE)

    def wait_for_service(self, timeout_sec: float) -> bool:
        """True once a design service answers discovery within timeout_sec."""
        return self._client.wait_for_service(timeout_sec=timeout_sec)

    def design(self, request: ComputeDesign.Request,
               timeout_sec: float = 5.0) -> Optional[ComputeDesign.Response]:
        """One service round trip; None when no answer came within timeout_sec."""
        future = self._client.call_async(request)
        if not wait_for(future, timeout_sec):
            self._client.remove_pending_request(future)
            return None
        return future.result()
