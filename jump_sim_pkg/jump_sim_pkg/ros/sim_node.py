"""The sim node: builds the MuJoCo robot of a design, makes it jump, publishes what it measured."""

from __future__ import annotations

import collections
import dataclasses
import queue
import threading
import time
from typing import Callable, Optional

import mujoco
import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.executors import SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from jump_stack_pkg.wire import (ACTION_QOS, CLOCK_QOS, CLOCK_TOPIC, DESIGN_QOS, DESIGN_TOPIC,
                                  JOINT_STATES_QOS, JOINT_STATES_TOPIC, MARKERS_QOS,
                                  MARKERS_TOPIC, PHASE_QOS, PHASE_TOPIC, RESULT_QOS,
                                  RESULT_TOPIC, SIMULATE_ACTION,
                                  STATE_QOS, STATE_TOPIC, SWEEP_ID_PREFIX, TRAJECTORY_QOS,
                                  TRAJECTORY_TOPIC)
from jump_stack_pkg import diagnostics
from jump_stack_pkg.runtime import run_node
from jump_msgs_defs.action import SimulateJump
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, JumpState, JumpTrajectory, SimSettings

from jump_sim_pkg.ros import convert
from jump_sim_pkg.core import export
from jump_sim_pkg.core.jump import Phase, Sample, Status, run_jump
from jump_sim_pkg.ros import sim_params
from jump_sim_pkg.ros.control_link import ControlLink
from jump_sim_pkg.ros.live_streams import LIVE_BATCH, LiveStreams, RobotDescription
from jump_sim_pkg.core.outcome import Control, JumpOutcome
from jump_sim_pkg.core.world import SimState, World
from jump_sim_pkg.ros.world_services import WorldServices

# How long the action server keeps a finished goal's result for a client to fetch [s]. rclpy's
# 900 s kept every goal of a sweep, and each goal cost the server more than the one before
# (bench/bench_goals.py, 300 goals of 80 ms: 7 ms beyond the run at first, 14 ms for a new
# client after them; kept 10 s, 9.9 ms; kept 5 s, 6.9 ms throughout). Clients ask for the
# result as soon as the goal is accepted; every result is also kept on RESULT_TOPIC.
RESULT_KEPT_FOR = 5.0  # [s]
# Open goals (accepted, not yet answered) beyond which a new goal is refused (the client says
# so), rather than queued without bound: at about 40 ms a run, some 20 s of work.
MAX_QUEUED_RUNS = 500  # [goals]
# A paced run's action feedback: a state at every phase change, and between them one at most
# this often in wall time, enough for a live line (jumpctl jump) or a progress bar. An
# unpaced run, over in tens of milliseconds, sends its phase changes only.
FEEDBACK_PERIOD = 0.1  # [s] of wall time


@dataclasses.dataclass
class _Job:
    """Work of the world's (world_services.py) for the MuJoCo thread, and its Future."""

    work: Callable[[], object]
    done: Future


@dataclasses.dataclass
class _Run:
    """One queued MuJoCo run: a goal's (with its feedback, cancel check and result future)
    or auto mode's (none of those)."""

    design: DesignMsg
    settings: SimSettings
    feedback: Optional[Callable[[JumpState], None]] = None
    should_stop: Optional[Callable[[], bool]] = None
    done: Optional[Future] = None  # gets (JumpResult, JumpTrajectory)


class SimNode(Node):
    """Serves the SimulateJump action; optionally simulates every design it hears (auto mode).

    MuJoCo runs happen one at a time on a worker thread of their own, in the order they came:
    no callback ever waits for a run, so goals, cancel requests and parameters are served
    while one is under way. A goal's execute callback is a coroutine that awaits its run.
    """

    def __init__(self) -> None:
        super().__init__("sim_node")
        sim_params.declare(self)
        self._joint_pub = self.create_publisher(JointState, JOINT_STATES_TOPIC, JOINT_STATES_QOS)
        self._state_pub = self.create_publisher(JumpState, STATE_TOPIC, STATE_QOS)
        self._phase_pub = self.create_publisher(JumpState, PHASE_TOPIC, PHASE_QOS)
        self._clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, CLOCK_QOS)
        self._markers_pub = self.create_publisher(MarkerArray, MARKERS_TOPIC, MARKERS_QOS)
        self._description = RobotDescription(self,
                                             self.get_parameter("robot_state_publisher").value)
        self._control = ControlLink(self, self._joint_pub)
        self._result_pub = self.create_publisher(JumpResult, RESULT_TOPIC, RESULT_QOS)
        self._trajectory_pub = self.create_publisher(JumpTrajectory, TRAJECTORY_TOPIC,
                                                     TRAJECTORY_QOS)
        # One sim clock for the jumps and the world: a jump starts where the last run or step
        # ended, so /clock never goes back but where ResetSimulation resets the time.
        self._world = World(export.si_model)
        self._jumps = 0  # jump runs queued or under way (the world is left alone meanwhile)
        self._jumps_lock = threading.Lock()  # counted up here, down on the MuJoCo thread

        self._runs: "queue.Queue[Optional[_Run | _Job]]" = queue.Queue()
        self._goals_open = 0  # accepted goals whose _execute has not returned
        self._ran = collections.Counter()  # runs by their Status name, and "failed" (a bug)
        diagnostics.report_every_second(self, "simulation", self._status)
        # wakes the executor when a run is over, so the goal awaiting it resumes
        self._run_over = self.create_guard_condition(lambda: None)
        self._worker = threading.Thread(target=self._work, name="mujoco_runs", daemon=True)
        self._worker.start()
        self._action = ActionServer(self, SimulateJump, SIMULATE_ACTION, self._execute,
                                    goal_callback=self._on_goal,
                                    cancel_callback=lambda _: CancelResponse.ACCEPT,
                                    result_timeout=RESULT_KEPT_FOR, **ACTION_QOS)
        self.create_subscription(DesignMsg, DESIGN_TOPIC, self._on_design, DESIGN_QOS)
        param = lambda name: lambda: self.get_parameter(name).value  # noqa: E731
        self._world_services = WorldServices(
            self, self._world, self._on_worker, lambda: self._jumps > 0,
            param("control_rate"), param("real_time_factor"), self._clock_pub)
        topics = (STATE_TOPIC, PHASE_TOPIC, RESULT_TOPIC, TRAJECTORY_TOPIC, JOINT_STATES_TOPIC,
                  CLOCK_TOPIC, MARKERS_TOPIC)
        self.get_logger().info(f"serving {self.resolve_topic_name(SIMULATE_ACTION)}; publishing "
                               + ", ".join(map(self.resolve_topic_name, topics))
                               + f"; each run's URDF on {self._description.where()}")

    @property
    def _sim_clock(self) -> float:
        """[s] the sim clock: the world's time, which every jump run and world step advances."""
        return self._world.time

    @_sim_clock.setter
    def _sim_clock(self, value: float) -> None:
        self._world.time = value

    def _status(self) -> tuple[int, str, dict]:
        """Its status every second: the runs since it started, by outcome, those queued, and
        the sim clock."""
        ran = dict(self._ran)  # one copy: the worker thread counts on meanwhile
        trouble = self._description.trouble
        refused = self._control.refused + self._world_services.refused
        values = {"runs": sum(ran.values()), **ran, "queued": self._runs.qsize(),
                  "sim_clock": f"{self._sim_clock:.6f}",
                  "robot_description": trouble or self._description.destination,
                  "commands_refused": refused, "world": self._world.state.name}
        # a bug (the log says which), the robot not where RViz looks for it, or a controller
        # whose commands are not applied
        level = (diagnostics.WARN if ran.get("failed") or trouble or refused
                 else diagnostics.OK)
        outcomes = ", ".join(f"{n} {name}" for name, n in sorted(ran.items()))
        return level, (f"{values['runs']} runs ({outcomes or 'none yet'}), {values['queued']} "
                       f"queued, sim clock {self._sim_clock:.3f} s"
                       + (f"; robot_description: {trouble}" if trouble else "")
                       + (f"; {refused} commands refused, the last: "
                          f"{self._control.last_refusal}" if refused else "")), values

    def shutdown(self) -> None:
        """Stop the worker (a run under way sees the context shut down and cancels; a playing
        world pauses)."""
        self._world_services.stop()
        self._runs.put(None)
        self._worker.join(timeout=5.0)

    # --- running ----------------------------------------------------------------------------

    def simulate(self, design: DesignMsg, settings: SimSettings,
                 feedback: Optional[Callable[[JumpState], None]] = None,
                 should_stop: Optional[Callable[[], bool]] = None,
                 ) -> tuple[JumpResult, JumpTrajectory]:
        """Run one jump and publish its trajectory and result; every fault becomes a result
        with a status (and a trajectory of the samples taken, none if it never ran).

        Runs on the worker thread (or, in a script of yours, any one thread at a time)."""
        try:
            robot = convert.robot_from_design(design)
            config, controller = sim_params.config_for(self, settings)
            config.check()
        except (ValueError, ArithmeticError) as error:  # OverflowError: a design's magnitudes
            return self._refuse(design, error)
        offset = self._sim_clock
        design_id = design.design_id
        external = config.control == Control.EXTERNAL
        streams = LiveStreams(self, robot, design_id, offset,
                              LIVE_BATCH if config.real_time_factor == 0.0 else 1,
                              joint_states=not external)
        rows: list[tuple] = []  # every sample, for the run's JumpTrajectory
        urdf = export.urdf(robot)
        self._description.send(urdf)

        live_feedback = feedback is not None and config.real_time_factor > 0.0
        next_feedback = time.monotonic() + FEEDBACK_PERIOD  # [s] wall time

        def on_sample(sample: Sample) -> None:
            nonlocal next_feedback
            rows.append(convert.trajectory_row(sample))
            streams.publish(sample)
            if live_feedback and time.monotonic() >= next_feedback:
                next_feedback = time.monotonic() + FEEDBACK_PERIOD
                feedback(convert.state_msg(sample, design_id,
                                           convert.stamp(offset + sample.time)))

        def on_phase(sample: Sample) -> None:
            if not rows or sample.phase >= Phase.SETTLED:  # the run's first state, its last
                convert.add_event_row(rows, sample)
            streams.flush()  # the samples before a phase event go out before it
            state = convert.state_msg(sample, design_id, convert.stamp(offset + sample.time))
            self._phase_pub.publish(state)
            if feedback is not None:
                feedback(state)

        def stop() -> bool:
            return (should_stop is not None and should_stop()) or not rclpy.ok(
                context=self.context)

        commands, on_control = (self._outside_control(robot, config, controller, offset, urdf,
                                                      stop) if external else (None, None))
        outcome = run_jump(robot, config, on_sample, on_phase, stop, commands=commands,
                           on_control=on_control)
        if external:
            self._control.end(controller)
        self._sim_clock = offset + outcome.sim_time
        if outcome.landing_peak is not None and rows:
            convert.add_event_row(rows, outcome.landing_peak)
        streams.end(self._sim_clock)
        return self._publish_outcome(design, outcome, rows, offset, config.sample_period)

    def _outside_control(self, robot, config, controller: str, offset: float, urdf: str,
                         stop: Callable[[], bool]):
        """A run's command slot and on_control under outside control (control_link.py); the
        controller's URDF has the force the actuator gives in this run."""
        if config.force_scale != 1.0:
            urdf = export.urdf(dataclasses.replace(robot, force=robot.force * config.force_scale))
        return self._control.run(offset, urdf, controller, config.control_rate,
                                 config.command_timeout, stop)

    def _refuse(self, design: DesignMsg, error: ValueError
                ) -> tuple[JumpResult, JumpTrajectory]:
        """Publish the REJECTED result of a design or settings refused before any run, with an
        empty trajectory, so that a client learns why at once."""
        result = JumpResult(design_id=design.design_id, status=Status.REJECTED,
                            message=str(error), design=design)
        now = convert.stamp(self._sim_clock)  # nothing ran: the sim clock now
        result.header.stamp = now
        self._result_pub.publish(result)
        self.get_logger().warning(f"design {design.design_id}: refused: {error}")
        return result, convert.trajectory_msg([], design.design_id, now, now, 0.0)

    def _publish_outcome(self, design: DesignMsg, outcome: JumpOutcome, rows: list[tuple],
                         offset: float, sample_period: float
                         ) -> tuple[JumpResult, JumpTrajectory]:
        """Publish a finished run's trajectory and result, stamped at its end on the sim
        clock, and log the outcome."""
        end = convert.stamp(self._sim_clock)  # the run's end, on the sim clock
        trajectory = convert.trajectory_msg(rows, design.design_id, convert.stamp(offset), end,
                                            sample_period)
        self._trajectory_pub.publish(trajectory)  # before the result that a client awaits
        result = convert.result_msg(outcome, design)
        result.header.stamp = end  # as the run's streams: at the end of what it reports
        self._result_pub.publish(result)
        self.get_logger().info(
            f"design {design.design_id}: {outcome.status.name} h_max = {outcome.h_max:.6g} m "
            f"(predicted {design.predicted_h_max:.6g} m), {outcome.steps} steps of "
            f"{outcome.timestep:.3g} s in {outcome.wall_time:.3f} s wall; {outcome.message}")
        return result, trajectory

    def _on_goal(self, _goal) -> GoalResponse:
        # counted from acceptance to the end of _execute (both on the one executor thread), so
        # that a burst accepted before its runs are queued counts too
        if self._goals_open >= MAX_QUEUED_RUNS:
            self.get_logger().warning(f"goal refused: {MAX_QUEUED_RUNS} goals already open")
            return GoalResponse.REJECT
        self._goals_open += 1
        return GoalResponse.ACCEPT

    async def _execute(self, goal_handle) -> SimulateJump.Result:
        def feedback(state: JumpState) -> None:
            goal_handle.publish_feedback(SimulateJump.Feedback(state=state))

        done = Future()
        if self._world.state == SimState.PLAYING:  # the world has the MuJoCo thread
            done.set_result(self._refuse(goal_handle.request.design, ValueError(
                "the world is playing (simulation_interfaces); pause or stop it "
                "(SetSimulationState) to run a jump")))
        else:
            self._queue(_Run(goal_handle.request.design, goal_handle.request.settings,
                             feedback, lambda: goal_handle.is_cancel_requested, done))
        try:
            result, trajectory = await done
        except Exception as error:  # noqa: BLE001 - logged by _work; the goal says so
            result = JumpResult(design_id=goal_handle.request.design.design_id,
                                status=Status.FAILED, design=goal_handle.request.design,
                                message=f"the sim node failed: {type(error).__name__}: {error}")
            result.header.stamp = convert.stamp(self._sim_clock)  # nothing ran: its clock
            self._result_pub.publish(result)  # the monitor hears of it as of any run
            trajectory = JumpTrajectory(design_id=result.design_id)
        finally:
            self._goals_open -= 1
        if result.status == Status.CANCELLED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif result.status == Status.OK:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        answer = SimulateJump.Result(success=result.status == Status.OK,
                                     message=result.message, result=result)
        if goal_handle.request.include_trajectory:
            answer.trajectory = trajectory
        return answer

    def _on_design(self, design: DesignMsg) -> None:
        if design.design_id.startswith(SWEEP_ID_PREFIX):
            return  # a sweep's row: jumped by the sweep, its result follows on RESULT_TOPIC
        if not self.get_parameter("auto_simulate").value:
            return
        if self._world.state == SimState.PLAYING:
            self.get_logger().warning(f"design {design.design_id}: not simulated: the world "
                                      "is playing (simulation_interfaces)",
                                      throttle_duration_sec=5.0)
            return
        self._queue(_Run(design, SimSettings()))

    def _queue(self, run: _Run) -> None:
        with self._jumps_lock:
            self._jumps += 1
        self._runs.put(run)

    def _on_worker(self, work: Callable[[], object]) -> Future:
        """`work` run on the MuJoCo thread after what is queued: a Future of its return."""
        done = Future()
        self._runs.put(_Job(work, done))
        return done

    def _work(self) -> None:
        """The worker thread: every queued run, in turn, until shutdown."""
        while True:
            run = self._runs.get()
            if run is None or not rclpy.ok(context=self.context):
                return
            if isinstance(run, _Job):
                self._do(run)
                continue
            error = None
            try:
                result = self.simulate(run.design, run.settings, run.feedback,
                                       run.should_stop)
            except Exception as bug:  # not a fault of the run (those are results): goal aborts
                self.get_logger().error(f"design {run.design.design_id}: run failed: {bug!r}")
                error = bug
            self._ran["failed" if error else Status(result[0].status).name] += 1
            with self._jumps_lock:
                self._jumps -= 1
            if run.done is not None:
                if error is None:
                    run.done.set_result(result)
                else:
                    run.done.set_exception(error)
                self._run_over.trigger()


    def _do(self, job: _Job) -> None:
        try:
            job.done.set_result(job.work())
        except Exception as error:  # noqa: BLE001 - the caller's await raises it
            job.done.set_exception(error)
        self._run_over.trigger()


def main(args=None) -> None:
    # MuJoCo's own warnings (a diverging run's "Nan, Inf or huge value in QACC") go to the
    # node's log; its default handler wrote them to MUJOCO_LOG.TXT in the working directory.
    # The handler is process-wide, so it is set here, in the node's own process, not by every
    # SimNode built. The run itself reads the warning counts and ends DIVERGED either way.
    logger = get_logger("sim_node")
    mujoco.set_mju_user_warning(lambda text: logger.warning(f"MuJoCo: {text.strip()}"))
    run_node(SimNode, args, make_executor=SingleThreadedExecutor,
             on_exit=lambda node: node.shutdown())


if __name__ == "__main__":
    main()
