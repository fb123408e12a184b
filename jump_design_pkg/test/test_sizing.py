"""Strict sizing and the leg's load margins (no ROS): the paper's answer unchanged by default,
the strict fixed point on its constraint and the smallest leg that meets it."""

import dataclasses
import math

import pytest

from jump_design_pkg.errors import Refused
from jump_design_pkg import model
# (J^, m^) of designs whose paper-sized leg buckles during the push, and of designs whose leg
# holds in the push (m^ = 0 asks for the optimum); on rigid ground every one buckles at landing.
OVERLOADED = [(0.92, 0.2), (3.0, 0.2), (3.0, 0.5)]
HOLDING = [(0.92, 0.0), (0.05, 20.0)]


def _min_margin(design: model.Design) -> float:
    return min(float(design.margin_design), float(design.margin_stroke),
               float(design.margin_landing))


@pytest.mark.parametrize("j_hat,m_hat", OVERLOADED + HOLDING)
def test_margins_are_the_buckling_load_over_each_load(j_hat, m_hat):
    design, _ = model.solve_design(0.1, jump_rate=j_hat, mass_rate=m_hat)
    assert ("stroke" in model.limits_broken(design)) == ((j_hat, m_hat) in OVERLOADED)
    # the paper's sizing: P_buc is the design load, exactly
    assert float(design.margin_design) == pytest.approx(1.0, rel=1e-12)


def test_the_issue_s_figures_stroke_load_1_96_and_5_7_times_p_buc_at_m_0_2():
    low, _ = model.solve_design(0.01, jump_rate=0.92, mass_rate=0.2)
    high, _ = model.solve_design(0.01, jump_rate=3.0, mass_rate=0.2)
    assert 1.0 / float(low.margin_stroke) == pytest.approx(1.956, abs=1e-3)
    assert 1.0 / float(high.margin_stroke) == pytest.approx(5.70, abs=1e-2)
    assert model.limits_broken(low) == ["stroke", "landing"] == model.limits_broken(high)


@pytest.mark.parametrize("k_saf", [1.0, 2.5])
@pytest.mark.parametrize("j_hat,m_hat", OVERLOADED + HOLDING)
@pytest.mark.parametrize("l", [0.01, 1.0])
def test_strict_sizing_meets_its_constraint_to_1e_9_with_the_smallest_leg(j_hat, m_hat, l,
                                                                          k_saf):
    c = dataclasses.replace(model.Constants(), k_saf=k_saf)
    strict, _ = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, c=c, sizing="strict")
    assert strict.sizing == "strict"
    assert abs(_min_margin(strict) / k_saf - 1.0) < 1e-9  # on the constraint: binding
    assert _min_margin(strict) >= k_saf  # and never a hair short of it
    assert not model.limits_broken(strict)
    paper, _ = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, c=c)
    # the same robot but for its leg: the same J^, m^ and F^ (every mass and F scale with d^2)
    for key in ("J_hat", "m_hat", "F_hat", "e_los", "h_max"):
        assert float(getattr(strict, key)) == pytest.approx(float(getattr(paper, key)),
                                                            rel=1e-12)
    # the smallest: a leg one part in a million thinner breaks the constraint
    scale = float(strict.d / paper.d)
    thinner = model.design_for_jump_rate(j_hat, float(strict.m_hat), l, c, scale * (1 - 1e-6))
    assert _min_margin(thinner) < k_saf * (1.0 - 1e-7)


def test_strict_sizing_of_a_leg_that_already_holds_is_the_paper_s_design():
    # a load factor high enough for the design load to bind over the landing's (about 95 P)
    c = dataclasses.replace(model.Constants(), k_loa=1e4)
    paper, _ = model.solve_design(1.0, jump_rate=0.92, c=c)
    strict, _ = model.solve_design(1.0, jump_rate=0.92, c=c, sizing="strict")
    assert not model.limits_broken(paper)
    for key in model.DESIGN_QUANTITIES:
        assert float(getattr(strict, key)) == pytest.approx(float(getattr(paper, key)),
                                                            rel=1e-9), key


def test_strict_sizing_of_a_force_mass_rate_question_holds_the_leg_too():
    strict, _ = model.solve_design(0.1, force_mass_rate=30.0, mass_rate=0.2, sizing="strict")
    paper, _ = model.solve_design(0.1, force_mass_rate=30.0, mass_rate=0.2)
    assert model.limits_broken(paper) == ["stroke", "landing"]
    assert not model.limits_broken(strict) and abs(_min_margin(strict) - 1.0) < 1e-9
    assert _min_margin(strict) >= 1.0
    assert float(strict.F_hat) == pytest.approx(30.0, rel=1e-12)


def test_the_paper_s_example_lands_at_50_times_its_buckling_load():
    design, _ = model.solve_design(1.0, jump_rate=0.92, mass_rate=1.9)
    # the figure the simulation measured before the library predicted it (issue: 50 P_buc)
    assert 1.0 / float(design.margin_landing) == pytest.approx(49.8, abs=0.1)


def test_an_unknown_sizing_is_refused_by_name():
    with pytest.raises(Refused) as refused:
        model.solve_design(0.1, jump_rate=0.92, sizing="loose")
    assert refused.value.field == "sizing"


def test_the_report_carries_the_sizing_the_margins_and_the_limits_broken():
    report = model.design_report(model.solve_design(0.01, jump_rate=3.0, mass_rate=0.2)[0],
                                      0, "x")
    assert report["sizing"] == "paper" and report["limits_broken"] == ["stroke", "landing"]
    assert [key for key in report if "margin" in key] == ["margin_design", "margin_stroke",
                                                          "margin_landing",
                                                          "margin_landing_locked"]
    assert report["margin_landing_locked"] == report["P_buc"] / report["P_land_locked"]
    assert math.isclose(report["margin_stroke"], 1.0 / 5.7, rel_tol=1e-3)
