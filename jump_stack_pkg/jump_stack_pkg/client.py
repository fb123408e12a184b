"""The stack's clients for scripts, each a node in a private rclpy context: `StackClient`
(design, simulate, sweep, verdicts), `DesignClient` (the design service), `RosClient` (their
base).

Two ways to wait, and never a callback that spins (a callback that waits for a future the
same executor must complete deadlocks it):
- `background=True`: a SingleThreadedExecutor spins in its own thread and callers block on
  futures from theirs. For clients with subscriptions that must be served at any time.
- `background=False`: no thread; the caller's thread spins an EventsExecutor until its own
  future is done. For request/response clients: one thread handoff fewer per call (the
  design service round trip drops from about 0.7 to about 0.45 ms here, see bench/).
"""

from __future__ import annotations

import threading
import time
import uuid
from typing import Callable, Optional

import rclpy
from rclpy.action import ActionClient
from rclpy.context import Context
from rclpy.signals import SignalHandlerOptions
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.task import Future

from jump_msgs_defs.action import SimulateJump, SimulateSweep
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpState, JumpVerdict, SimSettings
from jump_msgs_defs.srv import ComputeDesign

from jump_stack_pkg.runtime import destroy_node
from jump_stack_pkg.wire import (ACTION_QOS, DESIGN_SERVICE, SIMULATE_ACTION, SWEEP_ACTION,
                                 RESULT_TOPIC, VERDICT_QOS, VERDICT_TOPIC)

RESEND_AFTER = 1.0  # a design request still unanswered after this is sent again [s]
# How often a wait for a peer (a service, an action server, a monitor) looks again [s].
# rclpy's own wait_for_service and wait_for_server look every 0.25 s (rclpy issue #58), so a
# server discovered a few ms after the client was made cost a whole 0.25 s per wait.
POLL_PERIOD = 0.01  # [s]


def poll_until(ready: Callable[[], bool], timeout_sec: float,
               context: Optional[Context] = None) -> bool:
    """Look at ready() every POLL_PERIOD until it is true, timeout_sec passes or the context
    (if given) shuts down; its last answer."""
    deadline = time.monotonic() + timeout_sec
    while not ready():
        if time.monotonic() >= deadline or (context is not None and not context.ok()):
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
        """Shut the context down, stop the executor (and its thread), and destroy the node
        with everything it made (runtime.destroy_node)."""
        self.context.try_shutdown()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=0.5)
        destroy_node(self.node)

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

class _SerialActionClient(ActionClient):
    """An ActionClient whose requests and the handling of their responses cannot interleave.

    rclpy 7.1 sends a goal (result, cancel) request first and records its sequence number
    after; a response that the executor thread takes in between is dropped ("Ignoring
    unexpected goal response") and that request's future never completes: the goal, accepted
    by the server, has no handle at the client. Here sending and handling take one lock.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._serial = threading.RLock()

    def send_goal_async(self, *args, **kwargs):
        with self._serial:
            return super().send_goal_async(*args, **kwargs)

    def _get_result_async(self, goal_handle):
        with self._serial:
            return super()._get_result_async(goal_handle)

    def _cancel_goal_async(self, goal_handle):
        with self._serial:
            return super()._cancel_goal_async(goal_handle)

    async def execute(self, taken_data):
        with self._serial:
            return await super().execute(taken_data)


# While a goal runs, how often the client looks for signs that it is gone [s], and how long
# the action server may be missing from the graph before the goal is given up [s].
WATCH_PERIOD = 0.25  # [s]
SERVER_GONE_AFTER = 3.0  # [s]
# How long a goal request waits for the server's answer [s]; one answered later is cancelled.
GOAL_ANSWER_WAIT = 10.0  # [s]
# A probe of an action server's result service (ServerProbe) waits this long for its answer
# before it asks again [s].
PROBE_ANSWER_WAIT = 1.0  # [s]
# Verdicts a client remembers, the oldest forgotten first: every one on the topic arrives,
# a sweep's rows and auto mode's designs too.
KEPT_VERDICTS = 10000  # [verdicts]
# The feedback topic and the result service are not ordered: a run's last phase (SETTLED or
# ENDED) may come after its result. simulate() with on_feedback waits this long for it [s].
FEEDBACK_TAIL = 2.0  # [s]
LAST_PHASES = (JumpState.PHASE_SETTLED, JumpState.PHASE_ENDED)


class ServerProbe:
    """Whether an action server has discovered this client's own readers yet, so that its
    answer to a goal reaches us. Seen by the server only: rmw_fastrtps drops a service's
    answer to a client whose answer reader it has not matched within 100 ms ("client will
    not receive response"), and a goal sent the moment the client sees the server is answered
    into nothing when the server's discovery lags (a busy machine, a server with many
    endpoints). The probe asks the action's result service, with a plain client made after
    the action client, about a goal that does not exist: answered (STATUS_UNKNOWN), the server
    has matched the probe's reader, and with it every reader this node made before it, which
    its discovery announced earlier, in order, on the same reliable channel."""

    def __init__(self, client: "RosClient", action_type, action_name: str) -> None:
        self._client, self._heard = client, False
        self._probe = client.node.create_client(
            action_type.Impl.GetResultService, f"{action_name}/_action/get_result",
            qos_profile=ACTION_QOS["result_service_qos_profile"])

    def heard(self, timeout_sec: float) -> bool:
        """True once the server has answered a probe (at most timeout_sec from now)."""
        deadline = time.monotonic() + timeout_sec
        while not self._heard and time.monotonic() < deadline:
            if not poll_until(self._probe.service_is_ready, deadline - time.monotonic(),
                              self._client.context):
                break
            request = self._probe.srv_type.Request()
            request.goal_id.uuid = list(uuid.uuid4().bytes)
            future = self._probe.call_async(request)
            wait = min(PROBE_ANSWER_WAIT, max(0.0, deadline - time.monotonic()))
            self._heard = self._client.wait(future, wait)
            if not self._heard:
                self._probe.remove_pending_request(future)
        return self._heard


class StackClient(DesignClient):
    """Design service, SimulateJump action and the verdict topic, in one client node."""

    def __init__(self, name: str = "jump_client", namespace: str = "",
                 handle_signals: bool = True) -> None:
        # background: verdicts arrive while nobody waits
        super().__init__(name, background=True, namespace=namespace,
                         handle_signals=handle_signals)
        self._action = _SerialActionClient(self.node, SimulateJump, SIMULATE_ACTION,
                                           **ACTION_QOS)
        self._action_probe = ServerProbe(self, SimulateJump, SIMULATE_ACTION)
        self._verdicts: dict[str, JumpVerdict] = {}
        self._verdict_arrived = threading.Condition()
        self._verdict_sub = self.node.create_subscription(JumpVerdict, VERDICT_TOPIC,
                                                          self._on_verdict, VERDICT_QOS)
        self._sweep: Optional[ActionClient] = None  # made on the first sweep()
        self._sweep_probe: Optional[ServerProbe] = None  # with it
        self.last_sweep_goal = None  # the goal handle of the sweep under way (to cancel it)
        self.last_failure = ""  # why the last simulate() returned None

    def _on_verdict(self, verdict: JumpVerdict) -> None:
        with self._verdict_arrived:
            self._verdicts.pop(verdict.design_id, None)
            self._verdicts[verdict.design_id] = verdict  # the newest last
            while len(self._verdicts) > KEPT_VERDICTS:  # a long-lived client (jumpctl's daemon)
                self._verdicts.pop(next(iter(self._verdicts)))
            self._verdict_arrived.notify_all()

    def stack_ready(self, timeout_sec: float) -> bool:
        """True once design service, sim action and a monitor are all there (one deadline)."""
        deadline = time.monotonic() + timeout_sec

        def left() -> float:
            return max(0.0, deadline - time.monotonic())

        return (self.wait_for_service(left())
                and poll_until(self._action.server_is_ready, left(), self.context)
                and self.wait_for_monitor(left()))

    def wait_for_monitor(self, timeout_sec: float) -> bool:
        """True once a monitor listens to results and our verdict subscription is matched."""
        return poll_until(lambda: (self.node.count_subscribers(RESULT_TOPIC) > 0
                                   and self._verdict_sub.get_publisher_count() > 0),  # matched
                          timeout_sec, self.context)

    def simulate(self, design: DesignMsg, settings: SimSettings, timeout_sec: float = 600.0,
                 include_trajectory: bool = False,
                 on_feedback=None) -> Optional[SimulateJump.Result]:
        """Send a SimulateJump goal and wait for its result (with every state sample of the
        run in its trajectory if include_trajectory); on_feedback(state), if given, gets the
        action's feedback JumpStates (each phase change; a paced run's every 0.1 s of wall
        time too) on the client's executor thread. None when it was refused, timed out, or
        the run is gone: the monitor reported it missing (its sim node stopped sending news
        of it), or the action server left the graph for SERVER_GONE_AFTER. last_failure then
        says which."""
        self.last_failure = ""
        with self._verdict_arrived:  # a verdict on an earlier run of this design is stale now
            self._verdicts.pop(design.design_id, None)
        ended = threading.Event()  # the run's last phase has come as feedback
        if on_feedback is not None:
            told = on_feedback

            def on_feedback(state: JumpState) -> None:
                try:
                    told(state)
                finally:
                    if state.phase in LAST_PHASES:
                        ended.set()
        callback = self._guarded(on_feedback, lambda msg: msg.feedback.state)
        if not self._action_probe.heard(GOAL_ANSWER_WAIT):
            self.last_failure = (f"no sim node answered within {GOAL_ANSWER_WAIT:g} s "
                                 f"(its {SIMULATE_ACTION} result service)")
            return None
        goal_future = self._action.send_goal_async(SimulateJump.Goal(
            design=design, settings=settings, include_trajectory=include_trajectory),
            feedback_callback=callback)
        if not self._answered(goal_future, GOAL_ANSWER_WAIT):
            self.last_failure = (f"no sim node accepted the goal within "
                                 f"{GOAL_ANSWER_WAIT:g} s")
            return None
        handle = goal_future.result()
        if not handle.accepted:
            self.last_failure = ("the sim node refused the goal (it refuses new goals while "
                                 "its queue is full)")
            return None
        def run_gone() -> str:
            verdict = self._verdicts.get(design.design_id)
            return f"the run is gone: {verdict.reason}" if verdict and verdict.missing else ""

        result = self._await_result(handle, self._action, "the sim node", timeout_sec, run_gone)
        if result is not None and callback is not None:
            ended.wait(FEEDBACK_TAIL)
        return result

    def _answered(self, goal_future, timeout_sec: float) -> bool:
        """Whether a goal request was answered within timeout_sec. One not answered in time
        is withdrawn: should the server accept it after all (a busy node answers late), the
        goal is cancelled then, so that nothing runs that nobody waits for."""
        if self.wait(goal_future, timeout_sec):
            return True

        def withdraw(future) -> None:
            handle = future.result() if not future.cancelled() else None
            if handle is not None and handle.accepted:
                handle.cancel_goal_async()

        goal_future.add_done_callback(withdraw)
        return False

    def _guarded(self, on_feedback, part):
        """A feedback callback for send_goal_async that hands on_feedback part(message), or
        None without one. An exception of on_feedback's is logged and its later feedback
        dropped: raised on the executor thread, it would stop this client's every callback,
        and the goal's result would never be taken."""
        if on_feedback is None:
            return None
        failed = []

        def callback(msg) -> None:
            if failed:
                return
            try:
                on_feedback(part(msg))
            except Exception as error:  # noqa: BLE001 - the caller's code, reported once
                failed.append(error)
                self.node.get_logger().error(f"feedback callback failed, no more feedback "
                                             f"for this goal: {error!r}")

        return callback

    def _await_result(self, handle, action: ActionClient, server: str, timeout_sec: float,
                      gone=lambda: ""):
        """The result of an accepted goal, or None (last_failure says why) when gone() names a
        reason, the action server has left the graph for SERVER_GONE_AFTER, or timeout_sec
        passed; the goal is then cancelled."""
        result_future = handle.get_result_async()
        deadline, gone_since = time.monotonic() + timeout_sec, None
        while not self.wait(result_future, WATCH_PERIOD):
            now = time.monotonic()
            self.last_failure = gone()
            if action.server_is_ready():
                gone_since = None
            else:
                gone_since = now if gone_since is None else gone_since
                if not self.last_failure and now - gone_since >= SERVER_GONE_AFTER:
                    self.last_failure = (f"{server}'s action server left the ROS graph "
                                         f"{SERVER_GONE_AFTER:g} s ago")
            if not self.last_failure and now >= deadline:
                self.last_failure = f"no result within {timeout_sec:g} s"
            if self.last_failure:
                handle.cancel_goal_async()
                return None
        return result_future.result().result

    def sweep(self, goal: SimulateSweep.Goal, on_feedback=None,
              timeout_sec: float = 3600.0) -> Optional[SimulateSweep.Result]:
        """Send a SimulateSweep goal and wait for its result; on_feedback(feedback) gets each
        row's progress. None when no sweep node accepted it, no result came in time, or the
        sweep node has left the graph for SERVER_GONE_AFTER (last_failure says which)."""
        self.last_failure = ""
        if not poll_until(self._sweep_client().server_is_ready, 10.0, self.context):
            self.last_failure = "no sweep node serves the sweep action (waited 10 s)"
            return None
        callback = self._guarded(on_feedback, lambda msg: msg.feedback)
        if not self._sweep_probe.heard(GOAL_ANSWER_WAIT):
            self.last_failure = (f"no sweep node answered within {GOAL_ANSWER_WAIT:g} s "
                                 f"(its {SWEEP_ACTION} result service)")
            return None
        goal_future = self._sweep.send_goal_async(goal, feedback_callback=callback)
        if not self._answered(goal_future, GOAL_ANSWER_WAIT):
            self.last_failure = (f"no sweep node accepted the goal within "
                                 f"{GOAL_ANSWER_WAIT:g} s")
            return None
        if not goal_future.result().accepted:
            self.last_failure = "the sweep node refused the goal"
            return None
        self.last_sweep_goal = goal_future.result()
        return self._await_result(self.last_sweep_goal, self._sweep, "the sweep node",
                                  timeout_sec)

    def _sweep_client(self) -> ActionClient:
        """The SimulateSweep action client, made on first use."""
        if self._sweep is None:
            self._sweep = _SerialActionClient(self.node, SimulateSweep, SWEEP_ACTION,
                                              **ACTION_QOS)
            self._sweep_probe = ServerProbe(self, SimulateSweep, SWEEP_ACTION)
        return self._sweep

    def sweep_ready(self, timeout_sec: float) -> bool:
        """True once a sweep node and a monitor are both there (one deadline)."""
        deadline = time.monotonic() + timeout_sec
        return (poll_until(self._sweep_client().server_is_ready, timeout_sec, self.context)
                and self.wait_for_monitor(max(0.0, deadline - time.monotonic())))

    def verdict(self, design_id: str, timeout_sec: float = 10.0) -> Optional[JumpVerdict]:
        """The monitor's verdict on a design id, waiting up to timeout_sec for it."""
        with self._verdict_arrived:
            self._verdict_arrived.wait_for(lambda: design_id in self._verdicts, timeout_sec)
            return self._verdicts.get(design_id)
