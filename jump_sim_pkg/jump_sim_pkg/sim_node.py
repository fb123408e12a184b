"""The sim node: builds the MuJoCo robot of a design, makes it jump, publishes what it measured."""

from __future__ import annotations

import contextlib
import dataclasses
import math
import queue
import threading
from typing import Callable, Optional

import mujoco
import rclpy
from builtin_interfaces.msg import Time
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.executors import SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from jump_design_pkg.wire import (ACTION_QOS, CLOCK_QOS, CLOCK_TOPIC, DESIGN_QOS, DESIGN_TOPIC,
                                  JOINT_STATES_QOS, JOINT_STATES_TOPIC, MARKERS_QOS,
                                  MARKERS_TOPIC, PHASE_QOS, PHASE_TOPIC, RESULT_QOS,
                                  RESULT_TOPIC, ROBOT_DESCRIPTION_QOS, ROBOT_DESCRIPTION_TOPIC,
                                  SIMULATE_ACTION, STATE_QOS, STATE_TOPIC, SWEEP_ID_PREFIX)
from jump_design_pkg.runtime import run_node
from jump_msgs_defs.action import SimulateJump
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, JumpState, SimSettings

from jump_sim_pkg import convert, export
from jump_sim_pkg.cdr import (ClockEncoder, JointStateEncoder, JumpStateEncoder,
                            split_stamp)
from jump_sim_pkg.jump import Landing, Sample, SimConfig, Status, run_jump
from jump_sim_pkg.markers import RobotMarkers
from jump_sim_pkg.outcome import MIN_REAL_TIME_FACTOR
from jump_sim_pkg.report import LANDING_NAMES

JOINT_NAMES = ("leg_z", "stroke")  # the MuJoCo joints, in /joint_states order
# How long the action server keeps a finished goal's result for a client to fetch [s]. rclpy's
# 900 s kept every goal of a sweep, and each goal cost the server more than the one before
# (bench/bench_goals.py, 300 goals of 80 ms: 7 ms beyond the run at first, 14 ms for a new
# client after them; kept 10 s, 9.9 ms; kept 5 s, 6.9 ms throughout). Clients ask for the
# result as soon as the goal is accepted; every result is also kept on RESULT_TOPIC.
RESULT_KEPT_FOR = 5.0  # [s]
# Open goals (accepted, not yet answered) beyond which a new goal is refused (the client says
# so), rather than queued without bound: at about 40 ms a run, some 20 s of work.
MAX_QUEUED_RUNS = 500  # [goals]
# State samples held and published together when a run is not paced (real_time_factor 0),
# see _StatePublisher: 16 ms of sim time at 1 kHz, under 1 ms of wall time. Paced, each
# sample goes out at once.
STATE_BATCH = 16  # [samples]


def _stamp(seconds: float) -> Time:
    sec, nanosec = split_stamp(seconds)
    return Time(sec=sec, nanosec=nanosec)


def _next_on_grid(now: float, period: float) -> float:
    """The first multiple of period after now [s]; with period 0, now itself (every sample)."""
    return (math.floor(now / period) + 1.0) * period if period > 0.0 else now


def _float_param(description: str, low: float, high: float) -> ParameterDescriptor:
    return ParameterDescriptor(description=description, floating_point_range=[
        FloatingPointRange(from_value=low, to_value=high)])


class _StatePublisher:
    """Publishes a run's state samples: JointState, JumpState, and /clock at its own rate.

    The messages go out serialized (jump_sim_pkg.cdr), straight to the publishers' rcl handles:
    rclpy's Publisher.publish(bytes) is a type check and a handle guard around publish_raw,
    1.2 of its 1.8 us here, so the handles are held once for the whole run (`with`) instead
    of once a message. About 1.1 us a message (encoding 0.4-0.5, publish_raw 0.6) against
    5-6 us for filling and publishing a message object.
    (Publishing from a thread of its own, to overlap MuJoCo's steps, which release the GIL,
    was tried: handing each sample across made a 1 m run slower, about 95 ms against 52 ms.)

    A stream nobody subscribes to is not encoded or published: each publisher's matched
    subscriptions are counted every READER_CHECK_SAMPLES samples. A message delivered to a
    reader in another process costs rmw_fastrtps about 3 us (shared memory) to 4 us (UDP)
    more than one that goes nowhere (bench/), and twice that between MuJoCo's steps, whose
    work pushes the middleware's out of the CPU caches. So the encoded messages are held and
    published `batch` samples at a time, topic by topic (a 1 m run with both streams read:
    62 ms one by one, 43 ms in 16s), and at every flush(): before each phase event, and at
    the end of the run. Each topic's messages keep their order.
    Tried besides, in one process with both streams read: batches of 64 or of a whole phase
    (1.52-1.55 of the bare loop against 1.60-1.63 with 16), rmw_fastrtps's ASYNCHRONOUS
    publication mode (1.45-1.60, noisy; it is process-wide), and a thread that publishes
    through rcl with the GIL released (ctypes): slower than publishing in line.
    """

    READER_CHECK_SAMPLES = 50  # [samples]: a reader matched mid-run waits at most this long

    def __init__(self, joint_pub, state_pub, clock_pub, design_id: str, offset: float,
                 clock_period: float, joint_period: float, batch: int) -> None:
        self._publishers = (joint_pub, state_pub, clock_pub)
        self._handles = [pub.handle for pub in self._publishers]
        self._read = (True, True, True)  # which streams have readers: counted at once
        self._until_check = 0  # samples until the next count
        self._guard = contextlib.ExitStack()
        self._held: tuple[list[bytes], list[bytes], list[bytes]] = ([], [], [])
        self._batch = batch  # [samples] held before they are published; 1 = at once
        self._samples_held = 0
        self._encode_state = JumpStateEncoder(design_id, convert.STATE_FIELDS).encode
        self._encode_joint = JointStateEncoder(JOINT_NAMES).encode
        self._encode_clock = ClockEncoder().encode
        self._offset = offset  # [s] sim time of the run's start on /clock
        self._clock_period = clock_period  # [s] of sim time; 0 = with every sample
        self._next_clock = 0.0  # [s] sim time of the next /clock
        self._joint_period = joint_period  # [s] of sim time; 0 = with every sample
        self._next_joint = 0.0  # [s] sim time of the next JointState

    def __enter__(self) -> "_StatePublisher":
        for handle in self._handles:  # not destroyed while in use (rclpy defers it)
            self._guard.enter_context(handle)
        return self

    def __exit__(self, *exc) -> None:
        self.flush()
        self._guard.close()

    def publish(self, sample: Sample) -> None:
        """The run's on_sample."""
        self._until_check -= 1
        if self._until_check <= 0:
            self._until_check = self.READER_CHECK_SAMPLES
            self._read = tuple(pub.get_subscription_count() > 0 for pub in self._publishers)
        joint_read, state_read, clock_read = self._read
        joints, states, clocks = self._held
        sec, nanosec = split_stamp(self._offset + sample.time)
        if sample.time >= self._next_clock:  # on a grid of clock periods in sim time
            self._next_clock = _next_on_grid(sample.time, self._clock_period)
            if clock_read:
                clocks.append(self._encode_clock(sec, nanosec))
        if sample.time >= self._next_joint:  # on a grid of its own periods, too
            self._next_joint = _next_on_grid(sample.time, self._joint_period)
            if joint_read:
                joints.append(self._encode_joint(
                    sec, nanosec, (sample.leg_height, sample.stroke),
                    (sample.leg_velocity, sample.stroke_velocity),
                    (sample.ground_force, sample.actuator_force)))
        if state_read:
            states.append(self._encode_state(sec, nanosec, sample.phase,
                                             convert.state_values(sample)))
        self._samples_held += 1
        if self._samples_held >= self._batch:
            self.flush()

    def flush(self) -> None:
        """Publish every message held, topic by topic, in order."""
        for handle, held in zip(self._handles, self._held):
            publish_raw = handle.publish_raw
            for data in held:
                publish_raw(data)
            held.clear()
        self._samples_held = 0


class _MarkerPublisher:
    """The robot's MarkerArray (jump_sim_pkg.markers) on the JointState grid, while somebody
    subscribes (counted as _StatePublisher counts its readers). Published as a message object,
    not encoded by hand: at most one a state sample, and only while a viewer reads them."""

    def __init__(self, publisher, robot, offset: float, period: float) -> None:
        self._pub = publisher
        self._markers = RobotMarkers(robot)
        self._offset = offset  # [s] sim time of the run's start
        self._period = period  # [s] of sim time; 0 = with every sample
        self._next = 0.0  # [s] sim time of the next array
        self._until_check = 0  # samples until the readers are counted again
        self._read = False

    def publish(self, sample: Sample) -> None:
        self._until_check -= 1
        if self._until_check <= 0:
            self._until_check = _StatePublisher.READER_CHECK_SAMPLES
            self._read = self._pub.get_subscription_count() > 0
        if sample.time >= self._next:
            self._next = _next_on_grid(sample.time, self._period)
            if self._read:
                self._pub.publish(self._markers.update(sample,
                                                       _stamp(self._offset + sample.time)))


@dataclasses.dataclass
class _Run:
    """One queued MuJoCo run: a goal's (with its feedback, cancel check and result future)
    or auto mode's (none of those)."""

    design: DesignMsg
    settings: SimSettings
    feedback: Optional[Callable[[JumpState], None]] = None
    should_stop: Optional[Callable[[], bool]] = None
    done: Optional[Future] = None  # gets the JumpResult


class SimNode(Node):
    """Serves the SimulateJump action; optionally simulates every design it hears (auto mode).

    MuJoCo runs happen one at a time on a worker thread of their own, in the order they came:
    no callback ever waits for a run, so goals, cancel requests and parameters are served
    while one is under way. A goal's execute callback is a coroutine that awaits its run.
    """

    def __init__(self) -> None:
        super().__init__("sim_node")
        self.declare_parameter("force_scale", 1.0, _float_param(
            "the actuator delivers force_scale * F [-]", 1e-6, 1e3))
        self.declare_parameter("timestep", 0.0, _float_param(
            "MuJoCo timestep (Euler) on the ground and at impacts [s]; 0 = chosen from the "
            "robot's time scales", 0.0, 1.0))
        self.declare_parameter("flight_timestep", 0.0, _float_param(
            "MuJoCo timestep (RK4) in free flight [s]; 0 = sqrt(l/g)/100, at most the publish "
            "period", 0.0, 1.0))
        self.declare_parameter("landing_mode", "brake", ParameterDescriptor(
            description="landing model: brake (stroke as shock absorber, braked at up to F), "
                        "locked (stroke locked, the whole robot strikes), none (stop at the apex)"))
        self.declare_parameter("publish_rate", 1000.0, _float_param(
            "JumpState and JointState rate in sim time [Hz]; 0 = phase changes only", 0.0, 1e6))
        self.declare_parameter("clock_rate", 100.0, _float_param(
            "/clock rate in sim time [Hz], at most publish_rate; 0 = with every state sample. "
            "Each message published costs about 10 us of the run (see bench/)", 0.0, 1e6))
        self.declare_parameter("joint_state_rate", 0.0, _float_param(
            "/joint_states rate in sim time [Hz], at most publish_rate; 0 = with every state "
            "sample. RViz and robot_state_publisher (whose TF follows it) need far less than "
            "1 kHz, and each message delivered costs about 3 us of the run (see bench/)",
            0.0, 1e6))
        self.declare_parameter("real_time_factor", 0.0, _float_param(
            f"0 = as fast as possible, 1 = wall-clock real time, at least "
            f"{MIN_REAL_TIME_FACTOR:g} [-]", 0.0, 1e3))
        self.declare_parameter("damping_ratio", 1.0, _float_param(
            "damping ratio of the end stops, and of the ground contact without a foot (a foot's "
            "is the design's zeta_foot) [-]; 1 = critical", 1e-3, 100.0))
        self.declare_parameter("max_sim_time", 0.0, _float_param(
            "sim time limit of one run [s]; 0 = from the robot's time scales", 0.0, 1e5))
        self.declare_parameter("auto_simulate", False, ParameterDescriptor(
            description=f"simulate every design published on {DESIGN_TOPIC} (but a sweep's "
                        "rows, which the sweep node has jumped)"))
        # The values given at start-up are checked as later changes are (rclpy checks only
        # the declared ranges of those).
        checked = self._check_parameters([self.get_parameter(name) for name in
                                          ("landing_mode", "real_time_factor")])
        if not checked.successful:
            raise ValueError(checked.reason)
        self.add_on_set_parameters_callback(self._check_parameters)

        self._joint_pub = self.create_publisher(JointState, JOINT_STATES_TOPIC, JOINT_STATES_QOS)
        self._state_pub = self.create_publisher(JumpState, STATE_TOPIC, STATE_QOS)
        self._phase_pub = self.create_publisher(JumpState, PHASE_TOPIC, PHASE_QOS)
        self._clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, CLOCK_QOS)
        self._markers_pub = self.create_publisher(MarkerArray, MARKERS_TOPIC, MARKERS_QOS)
        self._description_pub = self.create_publisher(String, ROBOT_DESCRIPTION_TOPIC,
                                                      ROBOT_DESCRIPTION_QOS)
        self._result_pub = self.create_publisher(JumpResult, RESULT_TOPIC, RESULT_QOS)
        self._sim_clock = 0.0  # [s] sim time of all finished runs, so /clock never goes back

        self._runs: "queue.Queue[Optional[_Run]]" = queue.Queue()
        self._goals_open = 0  # accepted goals whose _execute has not returned
        # wakes the executor when a run is over, so the goal awaiting it resumes
        self._run_over = self.create_guard_condition(lambda: None)
        self._worker = threading.Thread(target=self._work, name="mujoco_runs", daemon=True)
        self._worker.start()
        self._action = ActionServer(self, SimulateJump, SIMULATE_ACTION, self._execute,
                                    goal_callback=self._on_goal,
                                    cancel_callback=lambda _: CancelResponse.ACCEPT,
                                    result_timeout=RESULT_KEPT_FOR, **ACTION_QOS)
        self.create_subscription(DesignMsg, DESIGN_TOPIC, self._on_design, DESIGN_QOS)
        self.get_logger().info(f"serving {SIMULATE_ACTION}; publishing {STATE_TOPIC}, {PHASE_TOPIC}, "
                               f"{RESULT_TOPIC}, /joint_states, /clock, {MARKERS_TOPIC}, "
                               f"{ROBOT_DESCRIPTION_TOPIC}")

    def _check_parameters(self, params) -> SetParametersResult:
        for param in params:
            if (param.name == "real_time_factor"
                    and 0.0 < param.value < MIN_REAL_TIME_FACTOR):
                return SetParametersResult(successful=False, reason=(
                    f"real_time_factor: 0 or at least {MIN_REAL_TIME_FACTOR:g}, "
                    f"got {param.value!r}"))
            if param.name == "landing_mode" and param.value not in LANDING_NAMES:
                return SetParametersResult(successful=False, reason=(
                    f"landing_mode: must be one of {sorted(LANDING_NAMES)}, "
                    f"got {param.value!r}"))
        return SetParametersResult(successful=True)

    def shutdown(self) -> None:
        """Stop the worker (a run under way sees the context shut down and cancels)."""
        self._runs.put(None)
        self._worker.join(timeout=5.0)

    # --- configuration ------------------------------------------------------------------------

    def config_for(self, settings: SimSettings) -> SimConfig:
        """The run's configuration: goal settings where given (non-zero), else parameters."""
        def pick(goal_value: float, name: str) -> float:
            return float(goal_value) if goal_value != 0.0 else self.get_parameter(name).value

        if settings.landing_mode == SimSettings.LANDING_DEFAULT:
            landing = LANDING_NAMES[self.get_parameter("landing_mode").value]
        elif settings.landing_mode in {int(mode) for mode in Landing}:
            landing = Landing(settings.landing_mode)
        else:
            raise ValueError(f"settings.landing_mode: unknown value {settings.landing_mode}")
        rate = self.get_parameter("publish_rate").value
        return SimConfig(force_scale=pick(settings.force_scale, "force_scale"),
                         timestep=pick(settings.timestep, "timestep"),
                         flight_timestep=pick(settings.flight_timestep, "flight_timestep"),
                         landing=landing,
                         max_sim_time=pick(settings.max_sim_time, "max_sim_time"),
                         sample_period=1.0 / rate if rate > 0.0 else 0.0,
                         real_time_factor=self.get_parameter("real_time_factor").value,
                         damping_ratio=self.get_parameter("damping_ratio").value)

    # --- running ----------------------------------------------------------------------------

    def simulate(self, design: DesignMsg, settings: SimSettings,
                 feedback: Optional[Callable[[JumpState], None]] = None,
                 should_stop: Optional[Callable[[], bool]] = None) -> JumpResult:
        """Run one jump and publish its result; every fault becomes a result with a status.

        Runs on the worker thread (or, in a script of yours, any one thread at a time)."""
        try:
            robot = convert.robot_from_design(design)
            config = self.config_for(settings)
            config.check()
        except ValueError as error:
            result = JumpResult(design_id=design.design_id, status=Status.REJECTED,
                                message=str(error), design=design)
            result.header.stamp = _stamp(self._sim_clock)  # nothing ran: the sim clock now
            self._result_pub.publish(result)
            self.get_logger().warning(f"design {design.design_id}: refused: {error}")
            return result
        offset = self._sim_clock
        design_id = design.design_id
        clock_rate = self.get_parameter("clock_rate").value
        joint_rate = self.get_parameter("joint_state_rate").value
        streams = _StatePublisher(self._joint_pub, self._state_pub, self._clock_pub,
                                  design_id, offset,
                                  1.0 / clock_rate if clock_rate > 0.0 else 0.0,
                                  1.0 / joint_rate if joint_rate > 0.0 else 0.0,
                                  STATE_BATCH if config.real_time_factor == 0.0 else 1)
        markers = _MarkerPublisher(self._markers_pub, robot, offset,
                                   1.0 / joint_rate if joint_rate > 0.0 else 0.0)
        # the robot of this run, for RViz, robot_state_publisher and a recording
        self._description_pub.publish(String(data=export.urdf(robot)))

        def on_sample(sample: Sample) -> None:
            streams.publish(sample)
            markers.publish(sample)

        def on_phase(sample: Sample) -> None:
            streams.flush()  # the samples before a phase event go out before it
            state = convert.state_msg(sample, design_id, _stamp(offset + sample.time))
            self._phase_pub.publish(state)
            if feedback is not None:
                feedback(state)

        def stop() -> bool:
            return (should_stop is not None and should_stop()) or not rclpy.ok(
                context=self.context)

        with streams:
            outcome = run_jump(robot, config, on_sample, on_phase, stop)
        self._sim_clock = offset + outcome.sim_time
        result = convert.result_msg(outcome, design)
        # on the sim clock, as the run's streams: at the end of what it reports
        result.header.stamp = _stamp(self._sim_clock)
        self._result_pub.publish(result)
        self.get_logger().info(
            f"design {design_id}: {outcome.status.name} h_max = {outcome.h_max:.6g} m "
            f"(predicted {design.predicted_h_max:.6g} m), {outcome.steps} steps of "
            f"{outcome.timestep:.3g} s in {outcome.wall_time:.3f} s wall; {outcome.message}")
        return result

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
        self._runs.put(_Run(goal_handle.request.design, goal_handle.request.settings, feedback,
                            lambda: goal_handle.is_cancel_requested, done))
        try:
            result = await done
        finally:
            self._goals_open -= 1
        if result.status == Status.CANCELLED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif result.status == Status.OK:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return SimulateJump.Result(success=result.status == Status.OK, message=result.message,
                                   result=result)

    def _on_design(self, design: DesignMsg) -> None:
        if design.design_id.startswith(SWEEP_ID_PREFIX):
            return  # a sweep's row: jumped by the sweep, its result follows on RESULT_TOPIC
        if self.get_parameter("auto_simulate").value:
            self._runs.put(_Run(design, SimSettings()))

    def _work(self) -> None:
        """The worker thread: every queued run, in turn, until shutdown."""
        while True:
            run = self._runs.get()
            if run is None or not rclpy.ok(context=self.context):
                return
            error = None
            try:
                result = self.simulate(run.design, run.settings, run.feedback, run.should_stop)
            except Exception as bug:  # not a fault of the run (those are results): goal aborts
                self.get_logger().error(f"design {run.design.design_id}: run failed: {bug!r}")
                error = bug
            if run.done is not None:
                if error is None:
                    run.done.set_result(result)
                else:
                    run.done.set_exception(error)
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
