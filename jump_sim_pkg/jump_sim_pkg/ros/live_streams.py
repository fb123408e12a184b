"""The sim node's outputs during a run: the live streams on their grids (JumpState,
JointState, /clock and the robot's markers) and the robot's URDF handed to
robot_state_publisher or published."""

from __future__ import annotations

import math
import threading
import time
from typing import Callable, Optional

from rcl_interfaces.srv import SetParameters
from rclpy.exceptions import InvalidServiceNameException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from jump_stack_pkg.wire import ROBOT_DESCRIPTION_QOS, ROBOT_DESCRIPTION_TOPIC
from jump_msgs_defs.msg import JumpState

from jump_sim_pkg.ros import convert
from jump_sim_pkg.core.outcome import Sample
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.ros.control_link import JOINT_NAMES, joint_state
from jump_sim_pkg.ros.markers import RobotMarkers

# Live messages an unpaced run holds and publishes together (LiveStreams): at the default
# 100 Hz, some 50 ms of sim time, about 1 ms of wall time.
LIVE_BATCH = 16  # [messages]
# How often a run's URDF held for a robot_state_publisher not yet discovered is offered again.
DESCRIBER_RETRY = 1.0  # [s]
# How long a robot_state_publisher may leave a URDF unanswered before the sim node says so and
# offers it again: a server that has only just discovered its client may drop the answer.
DESCRIBER_ANSWER_WAIT = 5.0  # [s]


def _next_on_grid(now: float, period: float) -> float:
    """The first multiple of period after now [s]; with period 0, now itself (every sample)."""
    return (math.floor(now / period) + 1.0) * period if period > 0.0 else now


def period_of(rate: float) -> float:
    """[s] of a rate [Hz]; 0 for a rate of 0 (every sample)."""
    return 1.0 / rate if rate > 0.0 else 0.0


class Stream:
    """One live stream of a run: which samples go out on it (the first at or after each
    multiple of its period of sim time; every sample with period 0), while it has a reader,
    counted every READER_CHECK_SAMPLES samples so that a viewer that subscribes mid-run is
    served from then on; and the samples held for it until flush()."""

    READER_CHECK_SAMPLES = 50  # [samples]: a reader matched mid-run waits at most this long

    def __init__(self, publisher: Publisher, period: float, fill: Callable) -> None:
        self.publisher = publisher
        self._period = period  # [s] of sim time
        self._fill = fill  # (sample, stamp) -> the message to publish
        self._next = 0.0  # [s] sim time of the next message
        self._until_check = 0  # samples until the readers are counted again
        self._read = True
        self._held: list[Sample] = []

    def take(self, sample: Sample) -> bool:
        """Hold the sample if it goes out on this stream; whether it does."""
        self._until_check -= 1
        if self._until_check <= 0:
            self._until_check = self.READER_CHECK_SAMPLES
            self._read = self.publisher.get_subscription_count() > 0
        if sample.time < self._next:
            return False
        self._next = _next_on_grid(sample.time, self._period)
        if self._read:
            self._held.append(sample)
        return self._read

    def flush(self, offset: float) -> None:
        """Publish the samples held, in order, stamped `offset` [s] on from their sim time."""
        for sample in self._held:
            self.publisher.publish(self._fill(sample, convert.stamp(offset + sample.time)))
        self._held.clear()


class LiveStreams:
    """A run's live streams: JumpState and JointState on the publish_rate grid of sim time
    (JointState on its own grid if joint_state_rate is set), /clock on clock_rate's, the
    robot's markers on JointState's; message objects filled in place and published through
    rclpy.

    An unpaced run holds the due samples and publishes `batch` messages at a time, topic by
    topic, and at every flush(): before each phase event and at the run's end. A message
    published between MuJoCo's steps, whose work pushes the middleware's out of the CPU
    caches, cost 28 us to a reader in another process, against 8 us a message in a batch
    of 16 (bench/bench_sim.py measures the run). A paced run publishes each sample at once.

    `node` is the sim node: its rate parameters and the publishers it made for these topics."""

    def __init__(self, node: Node, robot: RobotSpec, design_id: str, offset: float,
                 batch: int, joint_states: bool = True) -> None:
        """joint_states False: a run under outside control, whose /joint_states go out at
        its control periods (control_link.py), not on this grid."""
        rate = node.get_parameter("publish_rate").value
        joint_rate = node.get_parameter("joint_state_rate").value
        joint_period = period_of(joint_rate if joint_rate > 0.0 else rate)
        self._offset = offset  # [s] sim time of the run's start on /clock
        self._batch = batch  # [messages] held before they are published; 1 = at once
        self._state_msg = JumpState(design_id=design_id)
        self._joint_msg = JointState(name=list(JOINT_NAMES))
        self._clock_msg = Clock()
        self._markers = RobotMarkers(robot)
        self._clock = Stream(node._clock_pub, period_of(node.get_parameter("clock_rate").value),
                             self._clock_of)
        self._streams = [self._clock]
        if rate > 0.0:
            self._streams += [Stream(node._state_pub, period_of(rate), self._state_of),
                              Stream(node._markers_pub, joint_period, self._markers.update)]
            if joint_states:
                self._streams.append(Stream(node._joint_pub, joint_period, self._joint_of))
        self._messages_held = 0

    def publish(self, sample: Sample) -> None:
        """The run's on_sample."""
        for stream in self._streams:
            self._messages_held += stream.take(sample)
        if self._messages_held >= self._batch:
            self.flush()

    def flush(self) -> None:
        """Publish every message held, topic by topic, each topic's in order."""
        for stream in self._streams:
            stream.flush(self._offset)
        self._messages_held = 0

    def end(self, sim_clock: float) -> None:
        """The run is over: every message held goes out, and /clock says the sim clock at the
        run's end [s], where it stays until the next run, so that a node on sim time stamps
        what it does meanwhile (a design for the next run) at that run's start."""
        self.flush()
        end = convert.stamp(sim_clock)
        if end != self._clock_msg.clock and self._clock.publisher.get_subscription_count() > 0:
            self._clock.publisher.publish(self._clock_of(None, end))

    def _clock_of(self, _sample: Optional[Sample], stamp) -> Clock:
        self._clock_msg.clock = stamp
        return self._clock_msg

    def _state_of(self, sample: Sample, stamp) -> JumpState:
        return convert.state_msg(sample, self._state_msg.design_id, stamp, self._state_msg)

    def _joint_of(self, sample: Sample, stamp) -> JointState:
        return joint_state(sample, stamp, self._joint_msg)


class RobotDescription:
    """Where each run's robot goes as URDF, for RViz and a recording: on robot_description, by
    the sim node; or, where a robot_state_publisher owns that topic (the sim node's parameter
    robot_state_publisher, its name), as that node's robot_description parameter, through its
    set_parameters service: it then publishes the topic, and the robot's TF from joint_states.

    One request at a time, in the order of the runs. A URDF is held while the describer is not
    yet discovered (a launch starts them all at once) or still answering the one before, and
    offered again every DESCRIBER_RETRY; a request left unanswered DESCRIBER_ANSWER_WAIT is
    given up and its URDF held again, unless a newer run's is. `trouble` says why the last
    run's robot did not reach the describer."""

    def __init__(self, node: Node, describer: str) -> None:
        self._node = node
        self._describer = describer
        self.trouble = ""
        self._held: Optional[str] = None  # a URDF the describer has not got yet
        # the request out, when [s], and the URDF it carries
        self._asked: Optional[tuple[Future, float, str]] = None
        # taken on the worker thread (a run starts) and the executor's (the retry timer, an
        # answer); reentrant, as a done callback may come at once
        self._lock = threading.RLock()
        self._publisher = self._client = None
        if describer:
            try:
                self._client = node.create_client(SetParameters, f"{describer}/set_parameters")
            except InvalidServiceNameException as error:
                raise ValueError(f"robot_state_publisher: {error}") from None
            node.create_timer(DESCRIBER_RETRY, self._offer)
            self.destination = f"to {describer}"  # for the node's status
        else:
            self._publisher = node.create_publisher(String, ROBOT_DESCRIPTION_TOPIC,
                                                    ROBOT_DESCRIPTION_QOS)
            self.destination = "published"

    def where(self) -> str:
        """The topic or service the URDFs go to, resolved."""
        if self._publisher is not None:
            return self._node.resolve_topic_name(ROBOT_DESCRIPTION_TOPIC)
        return self._node.resolve_service_name(self._client.srv_name)

    def send(self, urdf: str) -> None:
        """A run's robot (not awaited: the describer parses it while the run starts; its
        joint names are every run's)."""
        if self._publisher is not None:
            self._publisher.publish(String(data=urdf))
            return
        with self._lock:
            self._held = urdf  # the newest run's: an older one held is passed over
        self._offer()

    def _offer(self) -> None:
        """Hand the URDF held on to the describer, where its service is there and no request
        is out; a request left unanswered for DESCRIBER_ANSWER_WAIT is given up and its URDF
        offered again (now, or at the next retry if the service is gone)."""
        with self._lock:
            if self._asked is not None:
                future, asked, urdf = self._asked
                if future.done():
                    self._asked = None
                elif time.monotonic() - asked > DESCRIBER_ANSWER_WAIT:
                    self._client.remove_pending_request(future)
                    self._asked = None
                    if self._held is None:
                        self._held = urdf
                    self.trouble = (f"{self._describer} did not answer within "
                                    f"{DESCRIBER_ANSWER_WAIT:g} s; offered again")
            if self._held is None or self._asked is not None:
                return  # nothing to send, or the next goes when this request is answered
            if not self._client.service_is_ready():
                self.trouble = (f"{self.where()} not there: the robot of the last run is not "
                                f"described")
                return
            future = self._client.call_async(SetParameters.Request(parameters=[
                Parameter("robot_description", value=self._held).to_parameter_msg()]))
            self._asked = (future, time.monotonic(), self._held)
            self._held = None
            future.add_done_callback(self._on_answer)

    def _on_answer(self, future) -> None:
        refused = [result.reason for result in future.result().results if not result.successful]
        self.trouble = (f"{self._describer} refused the run's URDF: {refused[0]}" if refused
                        else "")
        self._offer()  # a later run's, held meanwhile
