"""The foot in the design library (no ROS): the closed-form peak of a struck pad against the
equation of motion integrated step by step, the paper's figures untouched without a foot, and
the stiffest foot on its constraint."""

import dataclasses
import math

import pytest

from jump_design_pkg.errors import Refused
from jump_design_pkg import model
def _integrated_peak(mass, stiffness, zeta, speed, load, steps=200_000):
    """max G = k x + c x' of m x'' = load - G, x(0) = 0, x'(0) = speed, by classic RK4 over
    six natural periods (every peak of these lies in the first)."""
    damping = 2.0 * zeta * math.sqrt(stiffness * mass)
    dt = 6.0 * 2.0 * math.pi * math.sqrt(mass / stiffness) / steps

    def accel(x, v):
        return (load - stiffness * x - damping * v) / mass

    x, v, peak = 0.0, speed, damping * speed
    for _ in range(steps):
        k1x, k1v = v, accel(x, v)
        k2x, k2v = v + 0.5 * dt * k1v, accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v)
        k3x, k3v = v + 0.5 * dt * k2v, accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v)
        k4x, k4v = v + dt * k3v, accel(x + dt * k3x, v + dt * k3v)
        x += dt * (k1x + 2 * k2x + 2 * k3x + k4x) / 6.0
        v += dt * (k1v + 2 * k2v + 2 * k3v + k4v) / 6.0
        peak = max(peak, stiffness * x + damping * v)
    return peak


@pytest.mark.parametrize("zeta", [0.1, 0.5, 1.0, 2.0])
@pytest.mark.parametrize("speed, load", [(1.0, 0.0), (1.0, 2.0), (0.1, 5.0), (0.0, 3.0)])
def test_the_peak_of_a_struck_pad_is_its_equation_of_motion_s(zeta, speed, load):
    mass, stiffness = 2.0, 50.0  # any units
    closed = model.impact_peak(mass, stiffness, zeta, speed, load)
    assert closed == pytest.approx(_integrated_peak(mass, stiffness, zeta, speed, load),
                                   rel=1e-6)


def test_without_a_foot_the_paper_s_figures_and_the_rigid_loads_are_unchanged():
    design, _ = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9)
    g, m_l = design.constants.g, float(design.m_l)
    assert design.constants.k_foot == 0.0 and float(design.k_contact) == float(design.k_leg)
    assert float(design.P_str) == float(design.F) + m_l * g
    assert float(design.P_land) == pytest.approx(
        2.0 * float(design.v_jum) * math.sqrt(float(design.k_leg) * m_l) + float(design.P_str),
        rel=1e-15)
    assert float(design.P_land_locked) == pytest.approx(
        2.0 * float(design.v_jum) * math.sqrt(float(design.k_leg) * float(design.M))
        + float(design.M) * g, rel=1e-15)


def test_a_foot_is_in_series_with_the_leg_and_softens_every_load():
    rigid, _ = model.solve_design(1.0, jump_rate=0.92, mass_rate=1.9)
    k_leg = float(rigid.k_leg)
    c = dataclasses.replace(rigid.constants, k_foot=k_leg / 9.0)
    soft, _ = model.solve_design(1.0, jump_rate=0.92, mass_rate=1.9, c=c)
    assert float(soft.k_contact) == pytest.approx(k_leg / 10.0, rel=1e-12)
    assert float(soft.P_land) < float(rigid.P_land) and float(soft.P_land_locked) < float(
        rigid.P_land_locked)
    # the same robot: the foot changes no mass, force or prediction of the jump
    for key in ("M", "d", "F", "h_max", "P_buc"):
        assert float(getattr(soft, key)) == float(getattr(rigid, key))
    # the push steps the load from M g by F - m_b g, which a critically damped pad
    # overshoots by e^-2 of the step
    g = rigid.constants.g
    step = float(rigid.F) - float(rigid.m_b) * g
    assert float(soft.P_str) == pytest.approx(float(rigid.M) * g + step * (1 + math.exp(-2)),
                                              rel=1e-12)


@pytest.mark.parametrize("k_saf", [1.0, 2.5])
@pytest.mark.parametrize("l", [0.01, 0.1, 2.0])
@pytest.mark.parametrize("j_hat, m_hat", [(0.92, 1.9), (0.05, 20.0), (3.0, 20.0)])
def test_the_stiffest_foot_holds_the_landing_to_1e_9_and_a_stiffer_one_does_not(
        l, j_hat, m_hat, k_saf):
    c = dataclasses.replace(model.Constants(), k_saf=k_saf)
    design, _ = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, c=c, solve_foot=True)
    k_foot = design.constants.k_foot
    assert 0.0 < k_foot < float(design.k_leg)
    assert abs(float(design.margin_landing) / k_saf - 1.0) < 1e-9
    stiffer = model.design_for_jump_rate(j_hat, m_hat, l,
                                         dataclasses.replace(c, k_foot=k_foot * (1 + 1e-6)))
    assert float(stiffer.margin_landing) < k_saf * (1.0 - 1e-9)


def test_the_foot_is_solved_for_the_paper_s_leg_before_a_strict_sizing():
    # the foot holds the landing of the paper's leg with k_saf = 1.2 to spare; the strict leg
    # then grows for the rest, the design load k_loa m_b g that binds there
    c = dataclasses.replace(model.Constants(), k_saf=1.2)
    both, _ = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9, c=c, solve_foot=True,
                                 sizing="strict")
    paper, _ = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9, c=c)
    margins = [float(getattr(both, margin)) for _, margin, _ in model.LEG_LOADS.values()]
    assert min(margins) == pytest.approx(1.2, rel=1e-9) and model.limits_broken(both) == []
    assert both.constants.k_foot > 0.0 and both.sizing == "strict"
    assert float(both.margin_design) == pytest.approx(1.2, rel=1e-9)
    assert float(both.d) == pytest.approx(float(paper.d) * 1.2 ** 0.5, rel=1e-9)  # P_buc ~ d^4, P ~ d^2
    # where no foot saves the paper's leg (the push breaks it), the request is refused
    with pytest.raises(Refused, match="solve_foot"):
        model.solve_design(0.1, jump_rate=0.92, mass_rate=0.2, solve_foot=True,
                           sizing="strict")


def test_no_foot_is_needed_where_the_leg_holds_on_rigid_ground():
    c = dataclasses.replace(model.Constants(), k_loa=1e4)  # P_buc far above the landing
    design, _ = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9, c=c, solve_foot=True)
    assert design.constants.k_foot == 0.0 and "landing" not in model.limits_broken(design)


def test_a_leg_no_foot_can_save_is_refused_with_the_figures():
    # m^ = 0.2, J^ = 3: the push alone loads the leg 5.7 times P_buc
    with pytest.raises(Refused, match="solve_foot: no foot keeps") as refused:
        model.solve_design(0.01, jump_rate=3.0, mass_rate=0.2, solve_foot=True)
    assert refused.value.field == "solve_foot" and "F + m_l g" in str(refused.value)


@pytest.mark.parametrize("field, value", [("k_foot", -1.0), ("k_foot", math.inf),
                                          ("zeta_foot", 0.0), ("zeta_foot", math.nan)])
def test_a_bad_foot_is_refused_naming_the_constant(field, value):
    c = dataclasses.replace(model.Constants(), **{field: value})
    with pytest.raises(Refused, match=f"constants.{field}"):
        model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9, c=c)
