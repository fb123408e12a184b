"""The core's enums are the messages' constants, the CLI's landing choices are the core's, and
the nodes and clients that only read results do not load MuJoCo."""

import subprocess
import sys

import pytest
from jump_msgs_defs.msg import JumpResult, JumpState, JumpTrajectory, SimSettings

from jump_sim_pkg.ros import convert
from jump_sim_pkg.ros.convert import split_stamp
from jump_sim_pkg.core.outcome import Control, Landing, Phase, Sample, Status
from jump_sim_pkg.core.outcome import LANDING_NAMES


def _constants(message_class, prefix: str) -> dict[str, int]:
    return {name[len(prefix):]: getattr(message_class, name) for name in dir(message_class)
            if name.startswith(prefix) and name.isupper()}


@pytest.mark.parametrize("enum_class, message_class, prefix, extra", [
    (Phase, JumpState, "PHASE_", set()),
    (Status, JumpResult, "STATUS_", set()),
    (Landing, SimSettings, "LANDING_", {"DEFAULT"}),  # DEFAULT: a goal's "the node's"
    (Control, SimSettings, "CONTROL_", {"DEFAULT"}),
])
def test_each_core_enum_is_its_message_constants(enum_class, message_class, prefix, extra):
    constants = _constants(message_class, prefix)
    assert {m.name: int(m) for m in enum_class} == {
        name: value for name, value in constants.items() if name not in extra}


def test_the_command_line_offers_every_landing_mode_and_no_other():
    from jump_sim_pkg.cli.main import build_parser
    for command in ("jump", "sweep"):
        sub = build_parser()._subparsers._group_actions[0].choices[command]
        (landing,) = [a for a in sub._actions if a.dest == "landing"]
        assert sorted(landing.choices) == sorted(LANDING_NAMES) == ["brake", "locked", "none"]


def test_the_monitor_and_the_clients_do_not_load_mujoco():
    probe = ("import sys, jump_sim_pkg.ros.monitor_node, jump_stack_pkg.client, "
             "jump_design_pkg.design_node; print('mujoco' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"


def test_split_stamp_carries_a_rounded_up_second():
    assert split_stamp(1.9999999999) == (2, 0)  # not (1, 0): time never goes back
    assert split_stamp(2.5) == (2, 500_000_000)
    assert split_stamp(0.0) == (0, 0)
    times = [k * 1e-4 for k in range(30_000)]
    ns = [sec * 1_000_000_000 + nanosec for sec, nanosec in map(split_stamp, times)]
    assert all(b > a for a, b in zip(ns, ns[1:]))
    assert all(abs(n * 1e-9 - t) <= 0.5e-9 + 1e-15 * t for n, t in zip(ns, times))


def test_a_trajectory_has_a_column_for_every_state_field_and_its_rows_in_order():
    # JumpTrajectory's arrays are JumpState's float fields, plus time and phase
    fields = JumpTrajectory.get_fields_and_field_types()
    columns = {name for name, kind in fields.items() if kind.startswith("sequence")}
    assert columns == {"time", "phase", *convert.STATE_FIELDS}
    state = JumpState.get_fields_and_field_types()
    assert {f for f in convert.STATE_FIELDS} == {f for f, kind in state.items()
                                                  if kind == "double"}
    samples = [Sample(0.001 * k, Phase(k % 3), *[float(10 * k + j) for j in range(11)])
               for k in range(5)]
    msg = convert.trajectory_msg([convert.trajectory_row(s) for s in samples], "d7",
                                 convert.stamp(2.0), convert.stamp(2.004), 0.001)
    assert msg.design_id == "d7" and msg.sample_period == 0.001
    assert (msg.start.sec, msg.header.stamp.sec, msg.header.stamp.nanosec) == (2, 2, 4_000_000)
    assert list(msg.time) == [s.time for s in samples]
    assert list(msg.phase) == [int(s.phase) for s in samples]
    for field in convert.STATE_FIELDS:
        assert list(getattr(msg, field)) == [getattr(s, field) for s in samples], field
    empty = convert.trajectory_msg([], "d8", convert.stamp(0.0), convert.stamp(0.0), 0.0)
    assert all(len(getattr(empty, name)) == 0 for name in columns)
