"""The sweep node: serves /jump/sweep, a grid of designs designed, jumped and judged by the
sweep library (jump_sim_pkg.core.sweep), on Dask or in this process."""

from __future__ import annotations

import dataclasses
import os
import threading
import time
from typing import Optional

import rclpy

from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future

from jump_design_pkg.errors import Refused
from jump_design_pkg import model
from jump_stack_pkg import diagnostics
from jump_design_pkg.convert import constants_from_msg, design_msg_from_report, motor_from_msg
from jump_stack_pkg.runtime import run_node
from jump_stack_pkg.wire import (ACTION_QOS, DESIGN_TOPIC, RESULT_QOS, RESULT_TOPIC,
                                  SWEEP_ACTION, SWEEP_DESIGN_QOS, SWEEP_ID_PREFIX)
from jump_msgs_defs.action import SimulateSweep
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, SimSettings

from jump_sim_pkg.core import sweep
from jump_sim_pkg.ros.convert import result_msg_from_report, verdict_msg
from jump_sim_pkg.core.jump import Landing

# Most rows one goal may ask for: its result carries every row (about 1.5 kB each as a
# JumpResult with its Design and a JumpVerdict), so 10 000 rows are a 15 MB message. Larger
# design spaces: several goals, or `jumpctl sweep`, which holds no message of them.
MAX_GOAL_ROWS = 10_000  # [-]
RESULT_KEPT_FOR = 60.0  # [s] a finished goal's result waits for its client this long
# Feedback goes out at most this often, and with the last row: a progress bar needs no more,
# and a feedback message a row (each carrying its row's result and design) cost the sweep's
# process and its client for every one of hundreds of rows a second.
FEEDBACK_PERIOD = 0.1  # [s]


class SweepNode(Node):
    """Runs one sweep goal at a time (others wait their turn); publishes every row's design
    and result on the stack's topics, so a running monitor judges each one."""

    def __init__(self) -> None:
        super().__init__("sweep_node")
        self.declare_parameter("workers", 0, ParameterDescriptor(
            description="local Dask workers for a goal that asks for none; 0 = chosen (in "
                        "this process, or a local cluster of one per core where that is "
                        "sooner: sweep.choose_where), 1 = in this process",
            integer_range=[IntegerRange(from_value=0, to_value=1024)]))
        self.declare_parameter("scheduler", "", ParameterDescriptor(
            description="address of an existing Dask scheduler (tcp://host:8786) for goals "
                        "that name none; empty = a local cluster per goal"))
        # Dask's protocol carries pickles: a scheduler is code this node runs, so a peer on
        # the ROS graph may only pick one the node's operator allowed.
        self.declare_parameter("allowed_schedulers", "", ParameterDescriptor(
            description="comma-separated Dask scheduler addresses a goal's `scheduler` field "
                        "may name, besides the `scheduler` parameter's; empty = none (a goal "
                        "naming one is refused)"))
        self.declare_parameter("max_workers", min(os.cpu_count() or 1, sweep.MAX_WORKERS),
                               ParameterDescriptor(
            description="most local Dask workers a goal (or the workers parameter) may ask "
                        "for; default: this machine's cores (each worker holds some 200 MB)",
            integer_range=[IntegerRange(from_value=1, to_value=sweep.MAX_WORKERS)]))
        self._design_pub = self.create_publisher(DesignMsg, DESIGN_TOPIC, SWEEP_DESIGN_QOS)
        self._result_pub = self.create_publisher(JumpResult, RESULT_TOPIC, RESULT_QOS)
        self._one_at_a_time = threading.Lock()
        self._goal_count = 0
        self._rows_done = 0  # every sweep's, since it started
        self._current: Optional[SimulateSweep.Feedback] = None  # of the sweep under way
        diagnostics.report_every_second(self, "sweeps", self._status)
        # A goal's execute callback is a coroutine that awaits its sweep, which runs on a
        # thread of its own (one sweep at a time, the others wait for the lock there): no
        # executor thread is held, so cancel requests and new goals are served meanwhile.
        self._action = ActionServer(self, SimulateSweep, SWEEP_ACTION, self._execute,
                                    goal_callback=lambda _: GoalResponse.ACCEPT,
                                    cancel_callback=lambda _: CancelResponse.ACCEPT,
                                    callback_group=MutuallyExclusiveCallbackGroup(),
                                    result_timeout=RESULT_KEPT_FOR, **ACTION_QOS)
        self._sweep_over = self.create_guard_condition(lambda: None)  # wakes the executor
        self.get_logger().info(f"serving {self.resolve_topic_name(SWEEP_ACTION)}; every row on "
                               f"{self.resolve_topic_name(DESIGN_TOPIC)} and "
                               f"{self.resolve_topic_name(RESULT_TOPIC)}")

    def _status(self) -> tuple[int, str, dict]:
        """Its status every second: sweeps and rows since it started, the one under way."""
        current = self._current
        values = {"sweeps": self._goal_count, "rows_done": self._rows_done,
                  "current_rows_done": current.rows_done if current else 0,
                  "current_rows_total": current.rows_total if current else 0}
        now = (f"; under way: {current.rows_done} of {current.rows_total} rows"
               if current else "; idle")
        return (diagnostics.OK, f"{self._goal_count} sweeps, {self._rows_done} rows{now}",
                values)

    def plan(self, goal: SimulateSweep.Goal, id_prefix: str):
        """(points, settings, workers, scheduler) of a goal; Refused names a bad field."""
        grid = sweep.Grid(leg_length=list(goal.leg_length), jump_rate=list(goal.jump_rate),
                          force_mass_rate=list(goal.force_mass_rate),
                          mass_rate=list(goal.mass_rate) or [0.0],
                          force_scale=list(goal.force_scale) or [1.0],
                          ratio=list(goal.ratio) or [0.0])
        if grid.size() > MAX_GOAL_ROWS:
            raise Refused("grid", f"{grid.size()} designs; at most {MAX_GOAL_ROWS} in "
                                  "one goal (its result carries every row)")
        points = grid.points()
        s = goal.settings
        if s.landing_mode not in (SimSettings.LANDING_DEFAULT, *(int(m) for m in Landing)):
            raise Refused("settings.landing_mode", f"unknown value {s.landing_mode}")
        if s.control not in (SimSettings.CONTROL_DEFAULT, SimSettings.CONTROL_CANNED):
            raise Refused("settings.control", "a sweep's rows are jumped under the sim's own "
                                              "control (canned); outside control is a sim "
                                              "node's run (jumpctl jump --control external)")
        config = dataclasses.replace(
            sweep.DEFAULT_CONFIG, timestep=s.timestep, flight_timestep=s.flight_timestep,
            max_sim_time=s.max_sim_time,
            landing=(Landing(s.landing_mode) if s.landing_mode != SimSettings.LANDING_DEFAULT
                     else sweep.DEFAULT_CONFIG.landing))
        sizing = model.sizing_name(goal.sizing)
        settings = sweep.SweepSettings(
            constants=constants_from_msg(goal.constants, model.Constants()), config=config,
            id_prefix=id_prefix, sizing=sizing,
            motor=motor_from_msg(goal.motor) if goal.use_motor else None)
        settings.check()
        return points, settings, self._workers(goal), self._scheduler(goal)

    def _workers(self, goal: SimulateSweep.Goal) -> Optional[int]:
        """The local workers a goal gets (None: chosen); Refused beyond max_workers."""
        cap = self.get_parameter("max_workers").value
        field = "workers" if goal.workers else "the workers parameter"
        workers = goal.workers or self.get_parameter("workers").value or None
        if workers is not None and workers > cap:
            raise Refused(field, f"{workers}; at most {cap} local workers (this node's "
                                 "max_workers; for more, a cluster of your own: scheduler)")
        return workers

    def _scheduler(self, goal: SimulateSweep.Goal) -> Optional[str]:
        """The Dask scheduler a goal runs on (None: a local cluster or this process); Refused
        for one the node's parameters do not allow."""
        own = self.get_parameter("scheduler").value.strip()
        named = goal.scheduler.strip()
        if not named or named == own:
            return own or None
        allowed = [a.strip() for a in self.get_parameter("allowed_schedulers").value.split(",")
                   if a.strip()]
        if named not in allowed:
            raise Refused("scheduler", f"{named!r} is not one this node may use: a goal may "
                                       "name only those of the node's allowed_schedulers "
                                       f"parameter ({', '.join(allowed) or 'none'})")
        return named

    async def _execute(self, goal_handle) -> SimulateSweep.Result:
        done = Future()

        def run() -> None:
            try:
                with self._one_at_a_time:
                    done.set_result(self._sweep(goal_handle))
            except Exception as bug:  # noqa: BLE001 - the goal aborts saying why
                self.get_logger().error(f"sweep failed: {bug!r}")
                done.set_result((SimulateSweep.Result(
                    success=False, message=f"sweep failed: {type(bug).__name__}: {bug}"),
                    "abort"))
            self._sweep_over.trigger()

        threading.Thread(target=run, name="sweep", daemon=True).start()
        result, status = await done
        {"succeed": goal_handle.succeed, "abort": goal_handle.abort,
         "canceled": goal_handle.canceled}[status]()
        return result

    def _sweep(self, goal_handle) -> tuple[SimulateSweep.Result, str]:
        """Run a goal's sweep, publishing every row as it comes; its result and how the goal
        ends (the name of the goal handle's method)."""
        self._goal_count += 1
        # unique across goals and restarts; SWEEP_ID_PREFIX tells an auto-mode sim node that
        # this design is a sweep's row, jumped already
        prefix = f"{SWEEP_ID_PREFIX}{self._goal_count}-{time.time_ns() % 10**12:012d}-"
        try:
            points, settings, workers, scheduler = self.plan(goal_handle.request, prefix)
        except Refused as error:
            self.get_logger().warning(f"sweep refused: {error}")
            return SimulateSweep.Result(success=False, message=str(error)), "abort"
        feedback = SimulateSweep.Feedback(rows_total=len(points))
        next_feedback = [0.0]  # [s] monotonic time the next feedback may go out

        def on_row(row: dict) -> None:
            if not rclpy.ok(context=self.context):  # shutting down: the sweep stops next
                return
            design = design_msg_from_report(row["design"])
            result = result_msg_from_report(row["sim"], design,
                                            int(settings.config.landing))
            result.header.stamp = design.stamp = self.get_clock().now().to_msg()
            self._design_pub.publish(design)
            self._result_pub.publish(result)
            passed = bool(row["verdict"]["passed"])
            feedback.rows_done += 1
            self._rows_done += 1
            feedback.rows_passed += passed
            feedback.rows_failed += not passed
            now = time.monotonic()
            if now >= next_feedback[0] or feedback.rows_done == feedback.rows_total:
                next_feedback[0] = now + FEEDBACK_PERIOD
                feedback.last_result = result
                feedback.last_verdict = verdict_msg(design.design_id, row["verdict"])
                goal_handle.publish_feedback(feedback)

        where = scheduler or (f"{workers} local workers" if workers else "where it is soonest")
        self.get_logger().info(f"sweep of {len(points)} designs on {where}")
        self._current = feedback
        try:
            rows = sweep.run_sweep(points, settings, workers=workers, scheduler=scheduler,
                                   on_row=on_row,
                                   max_workers=self.get_parameter("max_workers").value,
                                   on_choice=lambda why: self.get_logger().info(f"sweep {why}"),
                                   should_stop=lambda: (goal_handle.is_cancel_requested
                                                        or not rclpy.ok(context=self.context)))
        except Refused as error:  # a cluster that cannot run the sweep
            return SimulateSweep.Result(success=False, rows_total=len(points),
                                        message=str(error)), "abort"
        except (OSError, TimeoutError, ValueError) as error:  # a scheduler it cannot reach
            return SimulateSweep.Result(success=False, rows_total=len(points),
                                        message=f"scheduler: {type(error).__name__}: {error}"
                                        ), "abort"
        finally:
            self._current = None
        return self._result_of(goal_handle, points, rows, settings)

    def _result_of(self, goal_handle, points: list[sweep.DesignPoint],
                   rows: list[Optional[dict]], settings: sweep.SweepSettings
                   ) -> tuple[SimulateSweep.Result, str]:
        """A finished sweep's result, every row done in it, and how the goal ends: cancelled if
        asked to and rows are missing, else succeeded."""
        done = [row for row in rows if row is not None]
        result = SimulateSweep.Result(rows_total=len(points), rows_done=len(done),
                                      rows_passed=sum(bool(r["verdict"]["passed"]) for r in done))
        for row in done:
            design = design_msg_from_report(row["design"])
            result.results.append(result_msg_from_report(row["sim"], design,
                                                         int(settings.config.landing)))
            result.verdicts.append(verdict_msg(design.design_id, row["verdict"]))
        result.message = (f"{result.rows_done} of {result.rows_total} rows done, "
                          f"{result.rows_passed} passed")
        if goal_handle.is_cancel_requested and len(done) < len(points):
            result.message = "cancelled: " + result.message
            return result, "canceled"
        result.success = True
        return result, "succeed"


def main(args=None) -> None:
    run_node(SweepNode, args, make_executor=MultiThreadedExecutor)


if __name__ == "__main__":
    main()
