"""The monitor's verdict logic, without ROS."""

import math

import pytest

from jump_sim_pkg.core.verdict import Tolerances, judge, relative_error

DESIGN = {"h_max": 0.092, "J_hat": 0.92, "v_jum": 1.3435, "e_los": 0.6552, "P_buc": 2.17e-1,
          "P_str": 0.04, "P_land": 0.1, "P_land_locked": 0.15}


def result(landing="brake", **changes):
    base = {"status": 0, "message": "ok", "h_max": 0.092, "jump_rate": 0.92,
            "v_liftoff": 1.3435, "e_los": 0.6552, "peak_leg_load_stroke": 0.04,
            "peak_leg_load_landing": 0.1, "settings": {"landing_mode": landing}}
    base.update(changes)
    return base


def test_agreement_passes_with_figures():
    verdict = judge(DESIGN, result(h_max=0.092 * 1.004, jump_rate=0.92 * 1.004), Tolerances())
    assert verdict["passed"] and verdict["leg_load_ok"]
    assert verdict["h_max_rel_error"] == pytest.approx(0.004)
    assert verdict["reason"].startswith("PASS") and "+0.400 %" in verdict["reason"]


def test_beyond_tolerance_fails_and_says_which():
    verdict = judge(DESIGN, result(e_los=0.6552 * 0.99), Tolerances())
    assert not verdict["passed"]
    assert "e_los" in verdict["reason"] and "h_max" not in verdict["reason"].split("FAIL: ")[1]


def test_tolerances_are_per_figure():
    loose = Tolerances(e_los=0.02)
    assert judge(DESIGN, result(e_los=0.6552 * 0.99), loose)["passed"]


def test_unfinished_simulation_fails_with_its_reason():
    verdict = judge(DESIGN, result(status=3, message="simulation diverged"), Tolerances())
    assert not verdict["passed"] and "diverged" in verdict["reason"]


def test_each_load_is_judged_against_its_prediction_for_the_landing_simulated():
    assert judge(DESIGN, result(peak_leg_load_landing=0.1 * 1.019), Tolerances())["passed"]
    off = judge(DESIGN, result(peak_leg_load_landing=0.1 * 1.03), Tolerances())
    assert not off["passed"] and "landing_load" in off["reason"].split("FAIL: ")[1]
    assert off["predicted_landing_load"] == 0.1 and off["landing_load_tolerance"] == 0.02
    # a locked landing is judged against the whole robot's strike, not the leg's
    locked = judge(DESIGN, result("locked", peak_leg_load_landing=0.15), Tolerances())
    assert locked["passed"] and locked["predicted_landing_load"] == 0.15
    assert not judge(DESIGN, result("locked"), Tolerances())["passed"]
    # no landing simulated: nothing to judge there, and no NaN in the fields
    alone = judge(DESIGN, result("none", peak_leg_load_landing=0.0), Tolerances())
    assert alone["passed"] and alone["landing_load_rel_error"] == 0.0
    assert "landing_load" not in alone["reason"]
    ringing = judge(DESIGN, result(peak_leg_load_stroke=0.04 * 1.2), Tolerances())
    assert not ringing["passed"] and "stroke_load" in ringing["reason"]
    assert judge(DESIGN, result(peak_leg_load_stroke=0.04 * 1.2),
                 Tolerances(stroke_load=0.25))["passed"]


def test_leg_overload_is_a_separate_finding():
    overloaded = {**DESIGN, "P_land": 5.0}  # predicted, and measured so
    verdict = judge(overloaded, result(peak_leg_load_landing=5.0), Tolerances())
    assert verdict["passed"] and not verdict["leg_load_ok"]
    assert verdict["leg_load_margin_landing"] == pytest.approx(0.217 / 5.0)
    assert verdict["reason"].startswith("LEG FAILS at landing: P_buc = 0.217 N")
    assert "; PASS: h_max" in verdict["reason"]  # the physics' finding, said second
    pushed = judge({**overloaded, "P_str": 1.0},
                   result(peak_leg_load_stroke=1.0, peak_leg_load_landing=5.0),
                   Tolerances())
    assert pushed["reason"].startswith("LEG FAILS during the push and at landing")
    unread = judge(overloaded, result(peak_leg_load_landing=math.nan), Tolerances())
    assert not unread["leg_load_ok"] and unread["reason"].startswith("LEG FAILS at landing")


def test_degenerate_prediction_fails_instead_of_crashing():
    empty = {key: 0.0 for key in DESIGN}
    verdict = judge(empty, result(), Tolerances())
    assert not verdict["passed"] and not verdict["leg_load_ok"]
    assert math.isinf(verdict["h_max_rel_error"])
    assert relative_error(float("nan"), 1.0) == math.inf


def test_a_failed_prediction_on_a_foot_says_what_the_foot_does():
    footed = {**DESIGN, "k_foot": 100.0}
    low = judge(footed, result(h_max=0.092 * 0.98), Tolerances())
    assert not low["passed"] and "on a foot" in low["reason"]
    assert "on a foot" not in judge(DESIGN, result(h_max=0.092 * 0.98), Tolerances())["reason"]
    assert "on a foot" not in judge(footed, result(), Tolerances())["reason"]
    ringing = judge(footed, result(peak_leg_load_stroke=0.04 * 1.2), Tolerances())
    assert not ringing["passed"] and "on a foot" not in ringing["reason"]  # not the pad's energy
