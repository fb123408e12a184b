"""What a ROS peer sends the stack's nodes, fuzzed: a design request, or a jump goal whose
design or settings carry a hostile number in one field (NaN, ±inf, 0, -0, the largest and
smallest doubles, a negative), or a landing mode out of its range. Each is answered: as a
design or jump that holds together, as a refusal whose message names a field, or (a jump that
went ahead) as the fault it met with its message, a diverged step say; never a success with a
NaN; and every node lives on (their processes are looked at after each)."""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jump_msgs_defs.msg import Design, JumpResult, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_sim_pkg.ros.stack import Stack

from conftest import DEADLINE

READY = 60.0  # [s] (a loaded 2-core machine)
HOSTILE = st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e308, -1e308,
                           5e-324, 1e-300, 1e300, 1e-9, 1e9])
DESIGN_FLOATS = sorted(name for name, kind in Design.get_fields_and_field_types().items()
                       if kind == "double")
SETTINGS_FLOATS = ["force_scale", "timestep", "flight_timestep", "max_sim_time", "control_rate",
                   "command_timeout"]
REQUEST_FLOATS = ["jump_rate", "leg_length", "mass_rate", "force_mass_rate"]
FAST = dict(landing_mode=SimSettings.LANDING_NONE)  # no landing: the fuzz is about the door
# What a run that went ahead may end in, besides OK, each with its message.
FAULTS = (JumpResult.STATUS_NO_JUMP, JumpResult.STATUS_DIVERGED, JumpResult.STATUS_TIMEOUT)
# A refusal's message: a field's name (dotted where it is a part's), a colon, the reason.
NAMES_A_FIELD = re.compile(r"^[a-z][a-z_]*(\.[a-z_]+)*: \S")


@pytest.fixture(scope="module")
def stack():
    """A design node, a sim node and a monitor, and a client that sees them."""
    from jump_stack_pkg.client import StackClient
    nodes = Stack(nodes=("design_node", "sim_node", "monitor_node")).start()
    client = StackClient("test_goal_fuzz")
    try:
        assert client.stack_ready(READY), "the stack did not come up"
        good = client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.1,
                                                   mass_rate=1.9))
        assert good.success, good.message
        yield nodes, client, good.design
    finally:
        client.close()
        nodes.stop()


def _finite_figures(message) -> bool:
    return all(math.isfinite(getattr(message, name)) for name, kind in
               message.get_fields_and_field_types().items() if kind == "double")


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(REQUEST_FLOATS), HOSTILE)
def test_a_design_request_with_a_hostile_number_is_answered_or_refused_by_name(
        stack, field, value):
    nodes, client, _ = stack
    request = ComputeDesign.Request(jump_rate=0.92, leg_length=0.1, mass_rate=1.9)
    setattr(request, field, value)
    if field == "force_mass_rate":
        request.jump_rate = 0.0  # one question at a time
    response = client.design(request, timeout_sec=DEADLINE)
    assert response is not None, f"no answer to {field}={value!r}"
    if response.success:
        assert _finite_figures(response.design), (field, value)
    else:  # `field: reason`, the field a request's or its design's
        assert NAMES_A_FIELD.match(response.message), (field, value, response.message)
    assert not nodes.dead(), f"{nodes.dead()} died of {field}={value!r}"


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(st.tuples(st.just("design"), st.sampled_from(DESIGN_FLOATS), HOSTILE),
                 st.tuples(st.just("settings"), st.sampled_from(SETTINGS_FLOATS), HOSTILE),
                 st.tuples(st.just("settings"), st.just("landing_mode"),
                           st.integers(4, 255))))
def test_a_jump_goal_with_a_hostile_field_is_judged_or_refused_and_the_nodes_live_on(
        stack, change):
    nodes, client, good = stack
    part, field, value = change
    design, run = Design(), SimSettings(**FAST)
    for name in Design.get_fields_and_field_types():
        setattr(design, name, getattr(good, name))
    setattr(design if part == "design" else run, field, value)
    design.design_id = f"fuzz-{part}-{field}"
    action = client.simulate(design, run, timeout_sec=4 * DEADLINE)
    assert action is not None, f"no result for {part}.{field}={value!r}: {client.last_failure}"
    if action.success:
        assert action.result.status == JumpResult.STATUS_OK
        assert _finite_figures(action.result), (part, field, value)
    elif action.result.status == JumpResult.STATUS_REJECTED:  # refused at the door
        assert NAMES_A_FIELD.match(action.result.message), (part, field, value,
                                                            action.result.message)
    else:  # run, and reported as the fault it met (a diverged step, a robot left standing)
        assert action.result.status in FAULTS and action.result.message, (
            part, field, value, action.result.status, action.result.message)
    assert not nodes.dead(), f"{nodes.dead()} died of {part}.{field}={value!r}"


def test_after_the_fuzz_a_good_design_still_jumps(stack):
    nodes, client, good = stack
    action = client.simulate(good, SimSettings(**FAST), timeout_sec=DEADLINE)
    assert action is not None and action.success, client.last_failure
    assert not nodes.dead()
