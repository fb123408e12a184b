"""Client of the whole stack for scripts: design -> simulate -> verdict, from any process."""

from __future__ import annotations

import threading
import time
from typing import Optional

from rclpy.action import ActionClient

from jump_design_pkg.client import DesignClient, poll_until
from jump_design_pkg.wire import (ACTION_QOS, RESULT_TOPIC, SIMULATE_ACTION, SWEEP_ACTION, VERDICT_QOS,
                                  VERDICT_TOPIC)
from jump_msgs_defs.action import SimulateJump, SimulateSweep
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpVerdict, SimSettings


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
# Verdicts a client remembers, the oldest forgotten first: every one on the topic arrives,
# a sweep's rows and auto mode's designs too.
KEPT_VERDICTS = 10000  # [verdicts]


class StackClient(DesignClient):
    """Design service, SimulateJump action and the verdict topic, in one client node."""

    def __init__(self, name: str = "jump_client", namespace: str = "",
                 handle_signals: bool = True) -> None:
        # background: verdicts arrive while nobody waits
        super().__init__(name, background=True, namespace=namespace,
                         handle_signals=handle_signals)
        self._action = _SerialActionClient(self.node, SimulateJump, SIMULATE_ACTION,
                                           **ACTION_QOS)
        self._verdicts: dict[str, JumpVerdict] = {}
        self._verdict_arrived = threading.Condition()
        self._verdict_sub = self.node.create_subscription(JumpVerdict, VERDICT_TOPIC,
                                                          self._on_verdict, VERDICT_QOS)
        self._sweep: Optional[ActionClient] = None  # made on the first sweep()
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
        callback = self._guarded(on_feedback, lambda msg: msg.feedback.state)
        goal_future = self._action.send_goal_async(SimulateJump.Goal(
            design=design, settings=settings, include_trajectory=include_trajectory),
            feedback_callback=callback)
        if not self.wait(goal_future, 10.0):
            self.last_failure = "no sim node accepted the goal within 10 s"
            return None
        handle = goal_future.result()
        if not handle.accepted:
            self.last_failure = ("the sim node refused the goal (it refuses new goals while "
                                 "its queue is full)")
            return None
        def run_gone() -> str:
            verdict = self._verdicts.get(design.design_id)
            return f"the run is gone: {verdict.reason}" if verdict and verdict.missing else ""

        return self._await_result(handle, self._action, "the sim node", timeout_sec, run_gone)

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
            return None
        callback = self._guarded(on_feedback, lambda msg: msg.feedback)
        goal_future = self._sweep.send_goal_async(goal, feedback_callback=callback)
        if not self.wait(goal_future, 10.0) or not goal_future.result().accepted:
            return None
        self.last_sweep_goal = goal_future.result()
        return self._await_result(self.last_sweep_goal, self._sweep, "the sweep node",
                                  timeout_sec)

    def _sweep_client(self) -> ActionClient:
        """The SimulateSweep action client, made on first use."""
        if self._sweep is None:
            self._sweep = _SerialActionClient(self.node, SimulateSweep, SWEEP_ACTION,
                                              **ACTION_QOS)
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
