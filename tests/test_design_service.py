"""The design service through a real design node in its own process."""

import json
import math
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from numpy.testing import assert_allclose
from rclpy.task import Future

from jump_stack_pkg.client import RESEND_AFTER, DesignClient
from jump_stack_pkg.wire import DESIGN_TOPIC
from jump_stack_pkg.qos import LATCHED_DESIGN
from jump_msgs_defs.msg import Design, DesignConstants
from jump_msgs_defs.srv import ComputeDesign

from conftest import run_jumpctl

NAN, INF = float("nan"), float("inf")


@pytest.fixture
def design_client(start_stack):
    start_stack(nodes=("design_node",))
    client = DesignClient("test_design_client")
    assert client.wait_for_service(timeout_sec=60.0), "design node did not come up"
    yield client
    client.close()


def request(**fields) -> ComputeDesign.Request:
    constants = fields.pop("constants", {})
    return ComputeDesign.Request(constants=DesignConstants(**constants), **fields)


def test_paper_results_at_every_leg_length(design_client):
    masses, diameters = [], []
    lengths = np.logspace(-2, 0, 9)
    for l in lengths:
        response = design_client.design(request(jump_rate=0.92, leg_length=float(l),
                                                mass_rate=1.9))
        assert response.success, response.message
        d = response.design
        assert abs(d.force_mass_rate - 6.45) <= 0.01
        assert_allclose(d.predicted_h_max, 0.92 * l, rtol=1e-12)
        assert_allclose(d.constants.e, 6.9e11)
        masses.append(d.total_mass)
        diameters.append(d.leg_diameter)
    assert abs(np.polyfit(np.log(lengths), np.log(masses), 1)[0] - 4.0) < 1e-9
    assert abs(np.polyfit(np.log(lengths), np.log(diameters), 1)[0] - 1.5) < 1e-9


def test_optimal_mass_rates_through_the_service(design_client):
    response = design_client.design(request(jump_rate=0.92, leg_length=1.0))
    assert response.success and response.design.mass_rate_optimal
    assert response.design.mass_rate_objective == ComputeDesign.Request.OBJECTIVE_MIN_FORCE_RATE
    assert abs(response.design.mass_rate - 0.7) <= 0.1
    response = design_client.design(request(force_mass_rate=6.44, leg_length=1.0))
    assert response.success, response.message
    assert response.design.mass_rate_objective == ComputeDesign.Request.OBJECTIVE_MAX_JUMP_RATE
    assert abs(response.design.mass_rate - 0.7) <= 0.1
    assert response.design.jump_rate > 0.92  # the optimum beats the paper's m_hat = 1.9


def test_constants_in_the_request_override_parameters(design_client):
    response = design_client.design(request(jump_rate=0.92, leg_length=1.0, mass_rate=1.9,
                                            constants={"e": 6.9e10, "k_loa": 10.0}))
    assert response.success, response.message
    assert response.design.constants.e == 6.9e10
    assert response.design.constants.k_loa == 10.0
    assert response.design.constants.rho_fra == 2700.0  # 0 = the node's parameter
    assert_allclose(response.design.buckling_load, response.design.design_load, rtol=1e-9)


@pytest.mark.parametrize("fields, field", [
    (dict(jump_rate=NAN, leg_length=1.0), "jump_rate"),
    (dict(jump_rate=INF, leg_length=1.0), "jump_rate"),
    (dict(jump_rate=-1.0, leg_length=1.0), "jump_rate"),
    (dict(jump_rate=0.0, leg_length=1.0), "jump_rate"),
    (dict(jump_rate=0.92, leg_length=NAN), "leg_length"),
    (dict(jump_rate=0.92, leg_length=0.0), "leg_length"),
    (dict(jump_rate=0.92, leg_length=-0.1), "leg_length"),
    (dict(jump_rate=0.92, leg_length=INF), "leg_length"),
    (dict(jump_rate=0.92, leg_length=1.0, mass_rate=-2.0), "mass_rate"),
    (dict(jump_rate=0.92, leg_length=1.0, mass_rate=NAN), "mass_rate"),
    (dict(jump_rate=0.92, leg_length=1.0, mass_rate=31.5), "mass_rate"),
    (dict(force_mass_rate=0.3, leg_length=1.0, mass_rate=1.9), "force_mass_rate"),
    (dict(jump_rate=0.92, leg_length=1.0, constants={"e": -5.0}), "constants.e"),
    (dict(jump_rate=0.92, leg_length=1.0, constants={"g": NAN}), "constants.g"),
    (dict(jump_rate=0.92, leg_length=1.0, constants={"n": INF}), "constants.n"),
])
def test_bad_input_is_refused_and_the_node_keeps_serving(design_client, fields, field):
    response = design_client.design(request(**fields))
    assert response is not None
    assert not response.success
    assert response.message.startswith(field + ":"), response.message
    good = design_client.design(request(jump_rate=0.92, leg_length=0.5, mass_rate=1.9))
    assert good.success and all(math.isfinite(getattr(good.design, f)) for f in (
        "total_mass", "force", "leg_diameter", "predicted_h_max"))


def test_late_subscriber_gets_the_last_design(design_client):
    response = design_client.design(request(jump_rate=1.5, leg_length=0.2, mass_rate=1.0))
    assert response.success
    heard = Future()  # the client spins only while it waits: wait() serves the subscription
    design_client.node.create_subscription(Design, DESIGN_TOPIC, heard.set_result,
                                           LATCHED_DESIGN)
    assert design_client.wait(heard, 10.0), "no design arrived on the transient-local topic"
    assert heard.result().design_id == response.design.design_id


def test_jumpctl_design_json_and_refusal(start_stack):
    done = run_jumpctl("design", "--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate",
                       "1.9", "--json")
    assert done.returncode == 0, done.stderr
    design = json.loads(done.stdout)
    keys = "m_b m_l m_fra m_act M d rho_act e_los F F_hat v_acc v_jum h_max P_buc".split()
    keys += "k_loa k_act n rho_fra E lacc_ratio g".split()
    assert set(keys) <= set(design)
    assert abs(design["F_hat"] - 6.45) < 0.01
    assert_allclose(design["h_max"], 0.092, rtol=1e-9)
    refused = run_jumpctl("design", "--jump-rate", "nan", "--leg-length", "0.1")
    assert refused.returncode == 2
    assert "jump_rate" in refused.stderr
    bad_set = run_jumpctl("design", "--jump-rate", "0.9", "--leg-length", "0.1", "--set", "X=1")
    assert bad_set.returncode == 2 and "--set" in bad_set.stderr
    # a request's 0 takes the design node's own k_foot: 0 cannot be asked for
    no_foot = run_jumpctl("design", "--jump-rate", "0.9", "--leg-length", "0.1", "--set",
                          "k_foot=0")
    assert no_foot.returncode == 2 and "leave --set k_foot out" in no_foot.stderr, no_foot.stderr
    table = run_jumpctl("design", "--jump-rate", "0.92", "--leg-length", "1", "--set", "E=6.9e10")
    assert table.returncode == 0, table.stderr
    assert "N/m^2" in table.stdout and "6.9e+10" in table.stdout


def test_an_overloaded_leg_is_flagged_and_strict_sizing_holds_it(design_client):
    paper = design_client.design(request(jump_rate=3.0, leg_length=0.01, mass_rate=0.2))
    assert paper.success, paper.message
    assert list(paper.design.limits_broken) == ["stroke", "landing"]
    assert paper.design.sizing == ComputeDesign.Request.SIZING_PAPER
    assert "WARNING: the leg buckles: stroke load (the push) = 5.7 P_buc" in paper.message
    strict = design_client.design(request(jump_rate=3.0, leg_length=0.01, mass_rate=0.2,
                                          sizing=ComputeDesign.Request.SIZING_STRICT))
    assert strict.success and "WARNING" not in strict.message, strict.message
    d = strict.design
    assert list(d.limits_broken) == [] and d.sizing == ComputeDesign.Request.SIZING_STRICT
    assert abs(d.landing_load_margin - 1.0) < 1e-9 and d.stroke_load_margin > 1.0
    assert d.leg_diameter > paper.design.leg_diameter
    assert_allclose(d.jump_rate, 3.0, rtol=1e-12)
    unknown = design_client.design(request(jump_rate=3.0, leg_length=0.01, sizing=7))
    assert not unknown.success and "sizing" in unknown.message


def test_the_service_solves_the_stiffest_foot_and_refuses_a_leg_no_foot_saves(design_client):
    footed = design_client.design(request(jump_rate=0.92, leg_length=0.1, mass_rate=1.9,
                                          solve_foot=True))
    assert footed.success, footed.message
    d = footed.design
    assert 0.0 < d.constants.k_foot < d.leg_axial_stiffness
    assert abs(d.landing_load_margin - 1.0) < 1e-9 and list(d.limits_broken) == []
    assert d.contact_stiffness < d.constants.k_foot and "WARNING" not in footed.message
    hopeless = design_client.design(request(jump_rate=3.0, leg_length=0.01, mass_rate=0.2,
                                            solve_foot=True))
    assert not hopeless.success and hopeless.message.startswith("solve_foot: no foot keeps")


@pytest.mark.parametrize("args", [
    ("--jump-rate", "0.92", "--leg-length", "0.1", "--mass-rate", "1.9"),
    ("--jump-rate", "3", "--leg-length", "0.01", "--mass-rate", "0.2", "--sizing", "strict",
     "--set", "k_saf=1.2", "--set", "E=6.9e10"),
    ("--force-mass-rate", "6.44", "--leg-length", "1"),
    ("--jump-rate", "0.92", "--leg-length", "2", "--solve-foot", "--set", "zeta_foot=0.5"),
])
def test_jumpctl_design_in_process_gives_the_service_s_numbers(start_stack, args):
    start_stack(nodes=("design_node",))
    here = run_jumpctl("design", *args, "--json")
    there = run_jumpctl("design", *args, "--json", "--service")
    assert here.returncode == 0 and there.returncode == 0, (here.stderr, there.stderr)
    mine, theirs = json.loads(here.stdout), json.loads(there.stdout)
    assert mine.pop("design_id") != theirs.pop("design_id")
    assert mine == theirs
    refused = run_jumpctl("design", "--jump-rate", "0.92", "--leg-length", "0.1",
                          "--mass-rate", "40")
    assert refused.returncode == 2 and "mass_rate" in refused.stderr, refused.stderr


def test_parameters_are_validated_when_set_at_run_time(design_client):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters


    setter = design_client.node.create_client(SetParameters, "/design_node/set_parameters")
    assert setter.wait_for_service(timeout_sec=60.0)

    def set_param(name, value):
        value_msg = (ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
                     if isinstance(value, float) else
                     ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value))
        future = setter.call_async(SetParameters.Request(
            parameters=[Parameter(name=name, value=value_msg)]))
        assert design_client.wait(future, 10.0)
        return future.result().results[0]

    for name, value in [("e", -1.0), ("e", NAN), ("k_loa", INF), ("rho_fra", 0.0),
                        ("n", "a string")]:
        outcome = set_param(name, value)
        assert not outcome.successful, (name, value)
    response = design_client.design(request(jump_rate=0.92, leg_length=1.0, mass_rate=1.9))
    assert response.design.constants.e == 6.9e11  # the refused values changed nothing
    assert set_param("e", 6.9e10).successful
    response = design_client.design(request(jump_rate=0.92, leg_length=1.0, mass_rate=1.9))
    assert response.success and response.design.constants.e == 6.9e10


def test_a_request_unanswered_for_a_second_is_sent_again():
    server = subprocess.Popen([sys.executable, str(pathlib.Path(__file__).with_name(
        "late_first_answer_server.py")), "/test/late_first_answer"])
    try:
        with DesignClient("test_resend", service="/test/late_first_answer") as client:
            assert client.wait_for_service(timeout_sec=60.0)
            t0 = time.monotonic()
            response = client.design(request(jump_rate=0.92, leg_length=1.0), timeout_sec=60.0)
            took = time.monotonic() - t0
            assert response is not None and response.success
            # the answer is the resent request's (the server's second), after the first's delay
            assert response.message == "2"
            assert took >= RESEND_AFTER
            assert client.design(request(jump_rate=0.92, leg_length=1.0)).message == "3"
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=60.0)
