"""The sim node's serialized stream messages, decoded by rclpy's own deserializer."""

from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_array_equal
from rclpy.serialization import deserialize_message, serialize_message

from jump_msgs_defs.msg import JumpState
from jump_sim_pkg import convert
from jump_sim_pkg.cdr import ClockEncoder, JointStateEncoder, JumpStateEncoder, split_stamp
from jump_sim_pkg.jump import Phase, Sample
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

finite = st.floats(allow_nan=False, allow_infinity=False)
stamps = st.tuples(st.integers(-2**31, 2**31 - 1), st.integers(0, 999_999_999))
# ids of every length mod 8, and non-ASCII text: the padding after each string differs
names = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\0"),
                max_size=11)


@settings(max_examples=300, deadline=None)
@given(names, names, stamps, st.sampled_from(list(Phase)), st.lists(finite, min_size=12,
                                                                     max_size=12))
def test_jump_state_decodes_to_the_sample(design_id, frame_id, stamp, phase, values):
    sample = Sample(values[0], phase, *values[1:])
    data = JumpStateEncoder(design_id, convert.STATE_FIELDS, frame_id).encode(
        *stamp, int(sample.phase), convert.state_values(sample))
    msg = deserialize_message(data, JumpState)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == stamp
    assert msg.header.frame_id == frame_id and msg.design_id == design_id
    assert msg.phase == phase
    for field in convert.STATE_FIELDS:
        assert getattr(msg, field) == getattr(sample, field), field
    # the same length as rclpy's own serialization of that message (padding differs: garbage)
    assert len(data) == len(serialize_message(msg))


@settings(max_examples=200, deadline=None)
@given(st.lists(names.filter(bool), min_size=1, max_size=4), names, stamps, st.data())
def test_joint_state_decodes(joint_names, frame_id, stamp, data):
    n = len(joint_names)
    position, velocity, effort = (data.draw(st.lists(finite, min_size=n, max_size=n))
                                  for _ in range(3))
    msg = deserialize_message(JointStateEncoder(tuple(joint_names), frame_id).encode(
        *stamp, position, velocity, effort), JointState)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == stamp
    assert msg.header.frame_id == frame_id and list(msg.name) == joint_names
    assert_array_equal(msg.position, position)
    assert_array_equal(msg.velocity, velocity)
    assert_array_equal(msg.effort, effort)


@given(stamps)
def test_clock_decodes(stamp):
    msg = deserialize_message(ClockEncoder().encode(*stamp), Clock)
    assert (msg.clock.sec, msg.clock.nanosec) == stamp


def test_split_stamp_carries_a_rounded_up_second():
    assert split_stamp(1.9999999999) == (2, 0)  # not (1, 0): time never goes back
    assert split_stamp(2.5) == (2, 500_000_000)
    assert split_stamp(0.0) == (0, 0)
    times = [k * 1e-4 for k in range(30_000)]
    ns = [sec * 1_000_000_000 + nanosec for sec, nanosec in map(split_stamp, times)]
    assert all(b > a for a, b in zip(ns, ns[1:]))
    assert all(abs(n * 1e-9 - t) <= 0.5e-9 + 1e-15 * t for n, t in zip(ns, times))
