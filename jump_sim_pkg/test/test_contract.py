"""The core's enums are the messages' constants, the CLI's landing choices are the core's, and
the nodes and clients that only read results do not load MuJoCo."""

import subprocess
import sys

import pytest
from jump_msgs_defs.msg import JumpResult, JumpState, SimSettings

from jump_design_pkg.wire import LANDING_MODES
from jump_sim_pkg.outcome import Landing, Phase, Status
from jump_sim_pkg.report import LANDING_NAMES


def _constants(message_class, prefix: str) -> dict[str, int]:
    return {name[len(prefix):]: getattr(message_class, name) for name in dir(message_class)
            if name.startswith(prefix) and name.isupper()}


@pytest.mark.parametrize("enum_class, message_class, prefix, extra", [
    (Phase, JumpState, "PHASE_", set()),
    (Status, JumpResult, "STATUS_", set()),
    (Landing, SimSettings, "LANDING_", {"DEFAULT"}),  # DEFAULT: a goal's "the node's"
])
def test_each_core_enum_is_its_message_constants(enum_class, message_class, prefix, extra):
    constants = _constants(message_class, prefix)
    assert {m.name: int(m) for m in enum_class} == {
        name: value for name, value in constants.items() if name not in extra}


def test_the_command_line_offers_every_landing_mode_and_no_other():
    assert sorted(LANDING_MODES) == sorted(LANDING_NAMES)


def test_the_monitor_and_the_clients_do_not_load_mujoco():
    probe = ("import sys, jump_sim_pkg.monitor_node, jump_sim_pkg.client, "
             "jump_design_pkg.design_node; print('mujoco' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
