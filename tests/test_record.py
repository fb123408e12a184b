"""`jumpctl jump --record`: a rosbag2 bag (MCAP storage) written by rosbags, read back by the
other well-kept library, mcap-ros2-support, which decodes every message with the schema the bag
carries: the topics, types and counts, and the messages against what jumpctl reported."""

import json

import mujoco
import yaml
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages

from jump_msgs_defs.msg import JumpState
from jump_sim_pkg.ros.record import TOPICS, offered_qos, type_name

from conftest import run_jumpctl

READY = 60.0  # [s] (a loaded 2-core machine)
JUMP = ("jump", "--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate", "1.9")


def test_a_recorded_jump_reads_back_with_an_independent_reader(start_stack, stack_client,
                                                               tmp_path):
    start_stack()
    assert stack_client.stack_ready(READY)
    # a jump before the recording: its design and result, kept by their publishers for late
    # subscribers, must not be in the bag
    assert run_jumpctl(*JUMP).returncode == 0
    run = run_jumpctl(*JUMP, "--record", str(tmp_path / "jump.mcap"), "--json")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    bag = tmp_path / "jump"
    assert "recorded" in run.stderr and str(bag) in run.stderr
    with open(bag / "jump.mcap", "rb") as stream:
        summary = make_reader(stream).get_summary()
        stream.seek(0)
        assert make_reader(stream).get_header().profile == "ros2"
    schemas = {channel.topic: summary.schemas[channel.schema_id]
               for channel in summary.channels.values()}
    assert {topic: (s.name, s.encoding) for topic, s in schemas.items()} == {
        "/" + topic.lstrip("/"): (type_name(msg_type), "ros2msg")  # in the root namespace
        for topic, msg_type, _ in TOPICS}
    messages: dict[str, list] = {}
    for message in read_ros2_messages(str(bag / "jump.mcap")):
        messages.setdefault(message.channel.topic, []).append(message)
    # ros2 bag's own index of the bag says the same
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["storage_identifier"] == "mcap" and meta["ros_distro"] == "jazzy"
    # each topic with the QoS its publishers offer, read back by rosbags' own reader: a replay
    # offers transient local where the stack keeps history (the design, results, verdicts)
    from rosbags.interfaces import QosDurability, QosReliability
    from rosbags.rosbag2 import Reader
    with Reader(bag) as reader:
        offered = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    assert offered == {"/" + topic.lstrip("/"): [offered_qos(qos)] for topic, _, qos in TOPICS}
    assert offered["/jump/design"][0].durability == QosDurability.TRANSIENT_LOCAL
    assert offered["/jump/verdict"][0].durability == QosDurability.TRANSIENT_LOCAL
    assert offered["/joint_states"][0].reliability == QosReliability.RELIABLE
    assert offered["/jump/state"][0].reliability == QosReliability.BEST_EFFORT
    assert {t["topic_metadata"]["name"]: t["message_count"]
            for t in meta["topics_with_message_count"] if t["message_count"]} == {
        topic: len(found) for topic, found in messages.items()}
    # what jumpctl reported, decoded from the bag
    design_id = report["design"]["design_id"]
    (design,) = [m.ros_msg for m in messages["/jump/design"]]
    assert design.design_id == design_id and design.leg_length == 0.1
    (result,) = [m.ros_msg for m in messages["/jump/result"]]
    assert result.design_id == design_id and result.h_max == report["sim"]["h_max"]
    (verdict,) = [m.ros_msg for m in messages["/jump/verdict"]]
    assert verdict.passed == report["verdict"]["passed"] and verdict.reason
    phases = [m.ros_msg.phase for m in messages["/jump/phase"] if m.ros_msg.design_id == design_id]
    assert phases[0] == JumpState.PHASE_CROUCHED and phases[-1] == JumpState.PHASE_SETTLED
    assert phases == sorted(phases)
    # one clock, the sim clock, for everything about the run, in order: its streams and phase
    # events within it, its result at its end, the verdict and its /diagnostics status there
    def seconds(stamp) -> float:
        return stamp.sec + 1e-9 * stamp.nanosec

    ours = [m.ros_msg for m in messages["/jump/phase"] if m.ros_msg.design_id == design_id]
    start, end = seconds(ours[0].header.stamp), seconds(ours[-1].header.stamp)
    assert [seconds(p.header.stamp) for p in ours] == sorted(seconds(p.header.stamp) for p in ours)
    assert abs(seconds(result.header.stamp) - end) < 1e-6 and end - start > 0.4
    assert seconds(verdict.header.stamp) == seconds(result.header.stamp)
    # the run's every sample, in one message stamped at its end, counted from its start
    (trajectory,) = [m.ros_msg for m in messages["/jump/trajectory"]]
    assert trajectory.design_id == design_id
    assert seconds(trajectory.header.stamp) == seconds(result.header.stamp)
    assert abs(seconds(trajectory.start) + result.sim_time - seconds(result.header.stamp)) < 1e-9
    assert len(trajectory.time) >= 0.999 * result.sim_time / trajectory.sample_period
    assert len(trajectory.leg_force) == len(trajectory.time)
    jump_status = [m.ros_msg for m in messages["/diagnostics"]
                   if any(s.hardware_id == design_id for s in m.ros_msg.status)]
    assert [seconds(a.header.stamp) for a in jump_status] == [seconds(verdict.header.stamp)]
    streamed = ([seconds(m.ros_msg.header.stamp) for topic in ("/jump/state", "/joint_states")
                 for m in messages[topic]]
                + [seconds(m.ros_msg.markers[0].header.stamp) for m in messages["/jump/markers"]]
                + [seconds(m.ros_msg.clock) for m in messages["/clock"]])
    assert all(start - 1e-9 <= t <= end + 1e-9 for t in streamed)
    urdf = mujoco.MjModel.from_xml_string(messages["/robot_description"][-1].ros_msg.data)
    assert abs(urdf.body("leg").mass[0] / design.leg_mass - 1.0) < 1e-9
    # stamped as received, in the order they came
    received = [m.log_time_ns for m in read_ros2_messages(str(bag / "jump.mcap"),
                                                          log_time_order=False)]
    # every message of the bag, whatever share of the best-effort streams a loaded machine
    # let through
    assert len(received) == sum(len(found) for found in messages.values())
    assert received == sorted(received) and received[0] > 0


def test_a_recording_never_overwrites_a_bag(tmp_path):
    (tmp_path / "taken").mkdir()
    refused = run_jumpctl(*JUMP, "--record", str(tmp_path / "taken"), timeout=60.0)
    assert refused.returncode == 2 and "exists already" in refused.stderr, refused.stderr
    nowhere = run_jumpctl(*JUMP, "--record", str(tmp_path / "no" / "bag"), timeout=60.0)
    assert nowhere.returncode == 2 and "does not exist" in nowhere.stderr, nowhere.stderr
