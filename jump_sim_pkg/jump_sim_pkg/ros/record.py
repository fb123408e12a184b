"""Recording what the stack publishes as a rosbag2 bag in MCAP storage, for `ros2 bag info` and
`play`, Foxglove and PlotJuggler.

The bag is written by rosbags (pure Python, no ROS install needed): it writes the rosbag2 folder
(metadata.yaml beside the .mcap) that `ros2 bag` reads, and each channel's schema as the full
`ros2msg` definition, generated from the .msg files, ours included. The messages go in as the
middleware delivered them, CDR bytes from raw subscriptions: nothing is decoded and encoded
again on the way. Each is stamped with the time it was received (as `ros2 bag record` does).
"""

from __future__ import annotations

import functools
import os
import pathlib
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from jump_stack_pkg import wire
from jump_msgs_defs.msg import Design, JumpResult, JumpState, JumpTrajectory, JumpVerdict

# Messages a recording's subscription of each topic keeps at least (reader_qos).
RECORD_DEPTH = 100  # [messages]
# Every topic of the stack a recording keeps: (topic, message type, QoS of its publishers).
TOPICS = (
    (wire.DESIGN_TOPIC, Design, wire.DESIGN_QOS),
    (wire.STATE_TOPIC, JumpState, wire.STATE_QOS),
    (wire.PHASE_TOPIC, JumpState, wire.PHASE_QOS),
    (wire.RESULT_TOPIC, JumpResult, wire.RESULT_QOS),
    (wire.TRAJECTORY_TOPIC, JumpTrajectory, wire.TRAJECTORY_QOS),
    (wire.VERDICT_TOPIC, JumpVerdict, wire.VERDICT_QOS),
    (wire.JOINT_STATES_TOPIC, JointState, wire.JOINT_STATES_QOS),
    (wire.CLOCK_TOPIC, Clock, wire.CLOCK_QOS),
    (wire.DIAGNOSTICS_TOPIC, DiagnosticArray, wire.DIAGNOSTICS_QOS),
    (wire.ROBOT_DESCRIPTION_TOPIC, String, wire.ROBOT_DESCRIPTION_QOS),
    (wire.MARKERS_TOPIC, MarkerArray, wire.MARKERS_QOS),
)


# What metadata.yaml names as the bag's distro: the one the stack's messages and QoS are of
# (rosbags writes its own name there).
ROS_DISTRO = "jazzy"


def offered_qos(profile):
    """A publisher's QoS (rclpy's QoSProfile) as rosbag2 keeps it in metadata.yaml (the
    rosbags type; the enums are rmw's in both), so that `ros2 bag play` offers what the
    stack's publishers offered: transient local where they keep history, reliable or not."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    def time_of(duration) -> QosTime:
        sec, nsec = divmod(duration.nanoseconds, 1_000_000_000)
        return QosTime(sec=sec, nsec=nsec)

    return Qos(history=QosHistory(int(profile.history)), depth=profile.depth,
               reliability=QosReliability(int(profile.reliability)),
               durability=QosDurability(int(profile.durability)),
               deadline=time_of(profile.deadline), lifespan=time_of(profile.lifespan),
               liveliness=QosLiveliness(int(profile.liveliness)),
               liveliness_lease_duration=time_of(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


def reader_qos(qos: QoSProfile) -> QoSProfile:
    """A recording's subscription of a topic published with `qos`: the same, keeping at least
    RECORD_DEPTH messages. A burst (a sweep's rows) comes faster than the executor takes each,
    and a reader as deep as the latched design's (1) would keep only the newest of it."""
    return QoSProfile(history=qos.history, depth=max(qos.depth, RECORD_DEPTH),
                      reliability=qos.reliability, durability=qos.durability)


def type_name(msg_type) -> str:
    """The ROS 2 name of a message class, `pkg/msg/Name`."""
    return f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"


def bag_folder(path: str) -> pathlib.Path:
    """The rosbag2 folder of `--record PATH`: PATH itself, or PATH without its .mcap suffix (its
    file inside is then PATH's name); ValueError says why it cannot be written."""
    target = pathlib.Path(path)
    folder = target.with_suffix("") if target.suffix.lower() == ".mcap" else target
    if not folder.name:
        raise ValueError(f"--record {path!r}: must name a bag")
    if folder.exists():
        raise ValueError(f"--record {path!r}: {str(folder)!r} exists already (a bag is never "
                         "overwritten)")
    if not folder.parent.is_dir() or not os.access(folder.parent, os.W_OK):
        raise ValueError(f"--record {path!r}: folder {str(folder.parent)!r} does not exist or "
                         "is not writable")
    return folder


def _typestore():
    """rosbags' Jazzy types, with this stack's messages from their installed .msg files."""
    from ament_index_python.packages import get_package_share_directory
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    ours = {}
    folder = pathlib.Path(get_package_share_directory("jump_msgs_defs")) / "msg"
    for msg in sorted(folder.glob("*.msg")):
        ours.update(get_types_from_msg(msg.read_text(), f"jump_msgs_defs/msg/{msg.stem}"))
    store.register(ours)
    return store


class Recorder:
    """Records every stack topic (TOPICS) into a new bag while open; a context manager.

    It holds what was published while it ran: each subscription asks for what its topic's
    publishers keep (transient local where they keep history), so that a message published
    after the recording began still reaches it when a publisher matches it late (discovery is
    not symmetric: a subscription can see a publisher before that publisher sees it), and
    the history from before the recording (the last design, 50 results) is left out by its
    source timestamp."""

    def __init__(self, node, path: str) -> None:
        from rosbags.rosbag2 import StoragePlugin, Writer

        self.folder = bag_folder(path)
        self._node = node
        self._lock = threading.Lock()  # the executor's threads and close()
        self.counts: dict[str, int] = {}
        self._writer = Writer(self.folder, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._start = time.time_ns()  # [ns] messages published before this are history
        self._heard: set[str] = set()  # nodes whose status it recorded (hardware_id)
        self._heard_changed = threading.Condition()
        self._diagnostics = node.resolve_topic_name(wire.DIAGNOSTICS_TOPIC)
        store = _typestore()
        self._subscriptions = []
        for relative, msg_type, qos in TOPICS:
            topic = node.resolve_topic_name(relative)  # as in the graph: /NS/jump/..., /clock
            connection = self._writer.add_connection(
                topic, type_name(msg_type), typestore=store, serialization_format="cdr",
                offered_qos_profiles=[offered_qos(qos)])
            self._subscriptions.append(node.create_subscription(
                msg_type, topic, functools.partial(self._write, connection), reader_qos(qos),
                raw=True))
            self.counts[topic] = 0

    def wait_matched(self, timeout_sec: float,
                     published=tuple(topic for topic, _, _ in TOPICS)) -> bool:
        """Until each subscription has matched the publishers the graph shows for its topic,
        and at least one on each topic of `published` (the stack's design, sim and monitor
        nodes publish on every one of TOPICS): a graph only just joined shows none yet.
        False if timeout_sec passed first."""
        wanted = {self._node.resolve_topic_name(topic) for topic in published}
        deadline = time.monotonic() + timeout_sec
        while time.monotonic() < deadline:
            if all(sub.get_publisher_count() >= max(self._node.count_publishers(sub.topic_name),
                                                    sub.topic_name in wanted)
                   for sub in self._subscriptions):
                return True
            time.sleep(0.01)
        return False

    def _write(self, connection, data: bytes, info) -> None:
        if info["source_timestamp"] < self._start:
            return  # a kept message from before the recording
        with self._lock:
            if self._writer is None:
                return
            self._writer.write(connection, time.time_ns(), data)
            self.counts[connection.topic] += 1
        with self._heard_changed:
            self._heard_changed.notify_all()
        if connection.topic == self._diagnostics:
            statuses = deserialize_message(data, DiagnosticArray).status
            with self._heard_changed:
                self._heard.update(status.hardware_id for status in statuses)
                self._heard_changed.notify_all()

    def wait_heard(self, nodes, timeout_sec: float) -> bool:
        """Until a status of each of `nodes` (fully qualified names) has reached the recording:
        every node of the stack publishes one a second, so its publishers have matched this
        recorder by then (a subscription matches a publisher before that publisher matches
        it, and a message sent in between would miss the bag). False if timeout_sec passed."""
        deadline = time.monotonic() + timeout_sec
        with self._heard_changed:
            return self._heard_changed.wait_for(lambda: set(nodes) <= self._heard,
                                                max(0.0, deadline - time.monotonic()))

    def wait_counted(self, wanted: dict[str, int], timeout_sec: float) -> bool:
        """Until the bag holds at least wanted[topic] messages on each topic (relative names
        as the wire has them); False if timeout_sec passed first."""
        wanted = {self._node.resolve_topic_name(topic): n for topic, n in wanted.items()}
        with self._heard_changed:
            return self._heard_changed.wait_for(
                lambda: all(self.counts.get(topic, 0) >= n for topic, n in wanted.items()),
                timeout_sec)

    def wait_ready(self, nodes, timeout_sec: float,
                   published=tuple(topic for topic, _, _ in TOPICS)) -> bool:
        """wait_matched(published), then wait_heard(nodes), within one timeout_sec: from then
        on, what those nodes publish is in the bag. False if the time passed first."""
        deadline = time.monotonic() + timeout_sec
        return (self.wait_matched(timeout_sec, published)
                and self.wait_heard(nodes, max(0.0, deadline - time.monotonic())))

    def summary(self) -> str:
        """What it recorded, in one line."""
        counts = {topic: n for topic, n in self.counts.items() if n}
        return (f"recorded {sum(counts.values())} messages on {len(counts)} topics into "
                f"{self.folder} (a rosbag2 bag, MCAP storage: ros2 bag info {self.folder})")

    def close(self) -> None:
        """Stop recording and finish the bag (its metadata.yaml and the MCAP's summary)."""
        for sub in self._subscriptions:
            self._node.destroy_subscription(sub)
        self._subscriptions.clear()
        with self._lock:
            if self._writer is not None:
                self._writer.close()
                self._writer = None
                self._name_the_distro()

    def _name_the_distro(self) -> None:
        """metadata.yaml's ros_distro: the stack's, where rosbags writes its own name."""
        metadata = self.folder / "metadata.yaml"
        text = metadata.read_text(encoding="utf-8")
        named = text.replace("ros_distro: rosbags\n", f"ros_distro: {ROS_DISTRO}\n", 1)
        if named != text:
            temporary = metadata.with_name("metadata.yaml.tmp")
            temporary.write_text(named, encoding="utf-8")
            os.replace(temporary, metadata)

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
