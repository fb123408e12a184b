"""Client side of the stack for scripts: a node in a private rclpy context.

Two ways to wait, never a callback that spins (see style.md):
- `background=True`: a SingleThreadedExecutor spins in its own thread and callers block on
  futures from theirs. For clients with subscriptions that must be served at any time.
- `background=False`: no thread; the caller's thread spins an EventsExecutor until its own
  future is done. For request/response clients: one thread handoff fewer per call (the
  design service round trip drops from about 0.7 to about 0.45 ms here, see bench/).
"""

from __future__ import annotations

import threading
import time
from typing import Callable, Optional

import rclpy
from rclpy.context import Context
from rclpy.signals import SignalHandlerOptions
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.task import Future

from jump_msgs_defs.srv import ComputeDesign

from jump_design_pkg.wire import DESIGN_SERVICE

RESEND_AFTER = 1.0  # a design request still unanswered after this is sent again [s]
# How often a wait for a peer (a service, an action server, a monitor) looks again [s].
# rclpy's own wait_for_service and wait_for_server look every 0.25 s (rclpy issue #58), so a
# server discovered a few ms after the client was made cost a whole 0.25 s per wait.
POLL_PERIOD = 0.01  # [s]


def poll_until(ready: Callable[[], bool], timeout_sec: float, context: Context) -> bool:
    """Look at ready() every POLL_PERIOD until it is true, timeout_sec passes or the context
    shuts down; its last answer."""
    deadline = time.monotonic() + timeout_sec
    while not ready():
        if time.monotonic() >= deadline or not context.ok():
            return ready()
        time.sleep(POLL_PERIOD)
    return True


def wait_for(future: Future, timeout_sec: float) -> bool:
    """Block the calling (non-executor) thread until the future is done or timeout; True if done."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    return done.wait(timeout_sec) or future.done()


def full_namespace(namespace: str) -> str:
    """A namespace as ROS writes it, `/a/b` (`a/b`, `/a/b/` and `` for the root are taken
    too); ValueError says why a name is none."""
    from rclpy.exceptions import InvalidNamespaceException
    from rclpy.validate_namespace import validate_namespace
    full = "/" + namespace.strip("/")
    try:
        validate_namespace(full)
    except InvalidNamespaceException as error:
        why = str(error).splitlines()[0].removeprefix("Invalid namespace: ")
        raise ValueError(f"namespace {namespace!r}: {why}") from None
    return full


def full_names(namespace: str, nodes) -> list[str]:
    """The fully qualified names of `nodes` in `namespace`: /sim_node, /left/sim_node, ..."""
    return [f"{namespace.rstrip('/')}/{name}" for name in nodes]


class RosClient:
    """A node in its own context, in `namespace` (where the stack's relative names resolve);
    close() destroys everything it made."""

    def __init__(self, name: str, background: bool = True, handle_signals: bool = True,
                 namespace: str = "") -> None:
        namespace = full_namespace(namespace)  # before anything is made: nothing to undo
        self.context = Context()
        # handle_signals=False leaves SIGINT and SIGTERM to the caller's own handlers
        rclpy.init(context=self.context, signal_handler_options=(
            SignalHandlerOptions.ALL if handle_signals else SignalHandlerOptions.NO))
        self.node = Node(name, namespace=namespace, context=self.context)
        self._thread: Optional[threading.Thread] = None
        self._spin_lock = threading.Lock()  # one caller's thread spins the executor at a time
        self._executor = (SingleThreadedExecutor(context=self.context) if background
                          else EventsExecutor(context=self.context))
        self._executor.add_node(self.node)
        if background:
            self._thread = threading.Thread(target=self._spin, name=f"{name}-executor",
                                            daemon=True)
            self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:  # noqa: BLE001 - the context was shut down under us while closing
            if self.context.ok():
                raise

    def wait(self, future: Future, timeout_sec: float) -> bool:
        """Block until the future is done or timeout_sec passed; True if done."""
        if self._thread is not None:
            return wait_for(future, timeout_sec)
        with self._spin_lock:
            self._executor.spin_until_future_complete(future, timeout_sec=timeout_sec)
        return future.done()

    def close(self) -> None:
        """Stop the executor (and its thread), destroy the node and shut the context down."""
        self.context.try_shutdown()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=0.5)
        self.node.destroy_node()

    def nodes_seen(self, names) -> list[str]:
        """Which of the given node names the ROS graph shows now in this client's namespace."""
        here = self.node.get_namespace()
        return sorted(set(names) & {name for name, namespace
                                    in self.node.get_node_names_and_namespaces()
                                    if namespace == here})

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class DesignClient(RosClient):
    """Calls the design service: `design(request)` returns the response or None on timeout.

    By default the calling thread spins during a call (background=False): fastest, and safe
    from several threads (calls take turns).
    """

    def __init__(self, name: str = "design_client", background: bool = False,
                 service: str = DESIGN_SERVICE, namespace: str = "",
                 handle_signals: bool = True) -> None:
        super().__init__(name, background, handle_signals=handle_signals, namespace=namespace)
        self._client = self.node.create_client(ComputeDesign, service)

    def wait_for_service(self, timeout_sec: float) -> bool:
        """True once a design service answers discovery within timeout_sec."""
        return poll_until(self._client.service_is_ready, timeout_sec, self.context)

    def design(self, request: ComputeDesign.Request,
               timeout_sec: float = 5.0) -> Optional[ComputeDesign.Response]:
        """One service round trip; None when no answer came within timeout_sec.

        A request without an answer after RESEND_AFTER is sent once more: a server that has
        only just discovered this client may drop its response (rmw_fastrtps waits 100 ms for
        the client's response reader to match, then warns "failed to send response
        (timeout)"). Designing is a pure function, so asking twice is safe; the server then
        publishes that design twice, under two design ids.
        """
        deadline = time.monotonic() + timeout_sec
        future = self._client.call_async(request)
        if self.wait(future, min(RESEND_AFTER, timeout_sec)):
            return future.result()
        self._client.remove_pending_request(future)
        left = deadline - time.monotonic()
        if left <= 0.0:
            return None
        self.node.get_logger().warning(
            f"no answer from {self._client.srv_name} within {RESEND_AFTER:g} s: asking again")
        future = self._client.call_async(request)
        if not self.wait(future, left):
            self._client.remove_pending_request(future)
            return None
        return future.result()
