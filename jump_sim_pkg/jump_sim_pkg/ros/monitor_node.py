"""The monitor node: checks every measured jump against its design's prediction."""

from __future__ import annotations

import collections
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from jump_design_pkg.convert import design_msg_to_dict
from jump_stack_pkg import diagnostics
from jump_stack_pkg.wire import (DESIGN_QOS, DESIGN_TOPIC, DIAGNOSTICS_TOPIC,
                                  PHASE_QOS, PHASE_TOPIC, RESULT_QOS, RESULT_TOPIC,
                                  SWEEP_ID_PREFIX, VERDICT_QOS, VERDICT_TOPIC)
from jump_stack_pkg.runtime import run_node
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, JumpState, JumpVerdict

from jump_sim_pkg.ros.convert import result_to_dict, verdict_msg
from jump_sim_pkg.core.verdict import TOLERANCE_NAMES, Tolerances, judge_run, leg_fails

KEPT_DESIGNS = 10000  # designs remembered for pairing, oldest forgotten first [-]
SUMMARY_TASK = "summary"  # the monitor's status every second: "monitor_node: summary"


class MonitorNode(Node):
    """Pairs designs and results by design id and publishes a verdict for each jump."""

    def __init__(self) -> None:
        super().__init__("monitor_node")
        defaults = Tolerances()
        for name in TOLERANCE_NAMES:
            self.declare_parameter(f"{name}_tolerance", getattr(defaults, name), ParameterDescriptor(
                description=f"largest |relative error| of {name} that passes [-]",
                floating_point_range=[FloatingPointRange(from_value=0.0, to_value=10.0)]))
        self.declare_parameter("result_timeout", 10.0, ParameterDescriptor(
            description="wall time without news of a started run before its result is "
                        "reported missing [s]",
            floating_point_range=[FloatingPointRange(from_value=0.1, to_value=3600.0)]))
        self.declare_parameter("expect_every_design", False, ParameterDescriptor(
            description="expect a result for every design heard (sim node in auto mode)"))
        self._designs: "collections.OrderedDict[str, DesignMsg]" = collections.OrderedDict()
        self._deadlines: dict[str, float] = {}  # design id -> monotonic time it is missing
        # design id -> sim-clock stamp of the last phase event of its run under way
        self._last_heard: dict[str, object] = {}
        # Runs that are over (result heard, or their last phase event, SETTLED or ENDED): a
        # phase event of theirs that arrives after the result (the two topics are not ordered)
        # must not re-arm a deadline. A new run starts CROUCHED.
        self._finished: "collections.OrderedDict[str, None]" = collections.OrderedDict()
        self._verdict_pub = self.create_publisher(JumpVerdict, VERDICT_TOPIC, VERDICT_QOS)
        self._diag_pub = diagnostics.status_publisher(self)
        self.create_subscription(DesignMsg, DESIGN_TOPIC, self._on_design, DESIGN_QOS)
        self.create_subscription(JumpState, PHASE_TOPIC, self._on_phase, PHASE_QOS)
        self.create_subscription(JumpResult, RESULT_TOPIC, self._on_result, RESULT_QOS)
        # Wall-clock timers, with use_sim_time too: /clock ticks only while a jump runs, and the
        # missing-result check and the summary must go on between jumps and before the first.
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.1, self._check_missing, clock=steady)
        self._counts = collections.Counter()  # judged, passed, failed, missing
        self._last = (DiagnosticStatus.OK, "no jump judged yet")  # level, what it was
        diagnostics.report_every_second(self, SUMMARY_TASK, self._summary, self._diag_pub)
        resolve = self.resolve_topic_name
        self.get_logger().info(f"checking {resolve(RESULT_TOPIC)} against "
                               f"{resolve(DESIGN_TOPIC)}; verdicts on {resolve(VERDICT_TOPIC)} "
                               f"and {DIAGNOSTICS_TOPIC}")

    def tolerances(self) -> Tolerances:
        return Tolerances(**{name: self.get_parameter(f"{name}_tolerance").value
                             for name in TOLERANCE_NAMES})

    def _arm(self, design_id: str) -> None:
        self._deadlines[design_id] = time.monotonic() + self.get_parameter("result_timeout").value

    def _on_design(self, design: DesignMsg) -> None:
        self._designs[design.design_id] = design
        while len(self._designs) > KEPT_DESIGNS:
            self._designs.popitem(last=False)
        if (self.get_parameter("expect_every_design").value
                and design.design_id not in self._finished):  # its result may come first
            self._arm(design.design_id)

    def _on_phase(self, state: JumpState) -> None:
        if state.phase == JumpState.PHASE_CROUCHED:
            self._finished.pop(state.design_id, None)
        if state.design_id in self._finished:
            return
        self._last_heard[state.design_id] = state.header.stamp
        if state.phase in (JumpState.PHASE_SETTLED, JumpState.PHASE_ENDED):
            # The run is over and its result follows at once. This also keeps a monitor that
            # starts late, and receives the sim node's last phase events (transient local),
            # from reporting earlier runs as missing whose results it does not receive (only
            # the last 50 are kept, qos.KEPT_RESULTS).
            self._finish(state.design_id)
        else:
            self._arm(state.design_id)  # a run is under way: news re-arms its deadline

    def _finish(self, design_id: str) -> None:
        """A run of this design is over: no deadline, and its late phase events are ignored."""
        self._deadlines.pop(design_id, None)
        self._last_heard.pop(design_id, None)
        self._finished[design_id] = None
        while len(self._finished) > KEPT_DESIGNS:
            self._finished.popitem(last=False)

    def _on_result(self, result: JumpResult) -> None:
        self._finish(result.design_id)
        design = self._designs.get(result.design_id)
        note = ""
        if design is None:
            design = result.design
            note = " (design not heard on the design topic; judged against the echoed design)"
        try:
            values = judge_run(design_msg_to_dict(design), result_to_dict(result),
                               self.tolerances(),
                               simulated=result.status != JumpResult.STATUS_REJECTED)
            values["reason"] += note
        except Exception as error:  # noqa: BLE001 - a bad result must not stop the monitor
            values = {"passed": False, "reason": f"FAIL: the result could not be judged: "
                                                 f"{type(error).__name__}: {error}"}
        self._publish(result.design_id, values, result.header.stamp)

    def _check_missing(self) -> None:
        now = time.monotonic()
        for design_id, deadline in list(self._deadlines.items()):
            if now >= deadline:
                del self._deadlines[design_id]
                timeout = self.get_parameter("result_timeout").value
                self._publish(design_id, {
                    "passed": False, "missing": True,
                    "reason": f"MISSING: no result for design {design_id} within {timeout:g} s "
                              "(sim node gone or stuck?)"}, self._last_heard.pop(design_id, None))

    def _publish(self, design_id: str, values: dict, stamp=None) -> None:
        """The verdict, stamped on the sim clock of what it reports (its result's stamp, or for
        a missing result the last phase event heard of the run), else on this node's clock."""
        verdict = verdict_msg(design_id, values)
        verdict.header.stamp = stamp if stamp is not None else self.get_clock().now().to_msg()
        self._verdict_pub.publish(verdict)
        # a leg that buckles during the push breaks the robot before it leaves the ground;
        # one that buckles at landing, after the jump it was designed for
        if not verdict.passed or "stroke" in leg_fails(values):
            level = DiagnosticStatus.ERROR
        elif not verdict.leg_load_ok:
            level = DiagnosticStatus.WARN
        else:
            level = DiagnosticStatus.OK
        figures = [KeyValue(key=key, value=f"{value:.9g}" if isinstance(value, float) else str(value))
                   for key, value in values.items() if key != "reason"]
        status = DiagnosticStatus(level=level,
                                  name=f"{diagnostics.status_prefix(self)}: jump vs prediction",
                                  message=verdict.reason, hardware_id=design_id,
                                  values=figures)
        self._diag_pub.publish(DiagnosticArray(header=verdict.header, status=[status]))
        self._counts["judged"] += 1
        self._counts["passed" if verdict.passed else
                     "missing" if verdict.missing else "failed"] += 1
        self._last = (level, f"last: design {design_id}: {verdict.reason}")
        # one call site per severity: rclpy refuses a call site that changes severity
        if verdict.passed and design_id.startswith(SWEEP_ID_PREFIX):
            # a sweep's passing rows, hundreds a second: on /diagnostics, not in the log
            self.get_logger().debug(f"design {design_id}: {verdict.reason}")
        elif verdict.passed:
            self.get_logger().info(f"design {design_id}: {verdict.reason}")
        else:
            self.get_logger().warning(f"design {design_id}: {verdict.reason}")


    def _summary(self) -> tuple[int, str, dict]:
        """The summary status: the level of the last verdict, how many were judged, how many
        runs are awaited now."""
        level, last = self._last
        counts = {name: self._counts[name] for name in ("judged", "passed", "failed", "missing")}
        counts["awaited"] = len(self._deadlines)
        message = ", ".join(f"{value} {name}" for name, value in counts.items()) + f"; {last}"
        return level, message, counts


def main(args=None) -> None:
    run_node(MonitorNode, args)


if __name__ == "__main__":
    main()
