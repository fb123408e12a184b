"""The design library against the paper's results and its own algebra (no ROS)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from jump_design_pkg.errors import Refused
from jump_design_pkg import model
PAPER = model.Constants()
LEG_LENGTHS = np.logspace(-2, 0, 21)  # [m]


def test_force_mass_rate_is_6_45_at_every_leg_length():
    design = model.design_for_jump_rate(0.92, 1.9, LEG_LENGTHS, PAPER)
    assert_allclose(design.F_hat, 6.45, atol=0.01)
    assert np.ptp(design.F_hat) < 1e-12


def test_elastic_similarity_exponents():
    design = model.design_for_jump_rate(0.92, 1.9, LEG_LENGTHS, PAPER)
    log_l = np.log(LEG_LENGTHS)
    assert abs(np.polyfit(log_l, np.log(design.M), 1)[0] - 4.0) < 1e-9
    assert abs(np.polyfit(log_l, np.log(design.d), 1)[0] - 1.5) < 1e-9
    assert abs(np.polyfit(log_l, np.log(design.F), 1)[0] - 4.0) < 1e-9


def test_table_one_human_scale_values():
    design = model.design_for_jump_rate(0.92, 1.9, 1.0, PAPER)
    # eq. (14) and eq. (9)(10) give the same total mass
    assert_allclose(design.M, model.total_mass(1.9, 1.0, PAPER), rtol=1e-12)
    assert_allclose(design.rho_act, math.sqrt(1000.0 / (1.9 * 2.9)) - 1.0, rtol=1e-12)
    assert_allclose(design.e_los, 1.9 / 2.9, rtol=1e-12)


def test_optimal_mass_rates_near_0_7():
    m_min_force, f_hat = model.optimal_mass_rate_min_force(0.92, PAPER.k_act)
    m_max_jump, j_hat = model.optimal_mass_rate_max_jump(6.44, PAPER.k_act)
    assert abs(m_min_force - 0.7) <= 0.1
    assert abs(m_max_jump - 0.7) <= 0.1
    # and they are optima to 1e-6: a dense grid around them finds nothing better
    grid = m_min_force + np.linspace(-1e-3, 1e-3, 20001)
    assert abs(grid[np.argmin(model.force_mass_rate_for_jump_rate(0.92, grid, PAPER.k_act))]
               - m_min_force) < 1e-6
    assert f_hat <= model.force_mass_rate_for_jump_rate(0.92, grid, PAPER.k_act).min() + 1e-12
    grid = m_max_jump + np.linspace(-1e-3, 1e-3, 20001)
    assert abs(grid[np.argmax(model.jump_rate_for_force_mass_rate(6.44, grid, PAPER.k_act))]
               - m_max_jump) < 1e-6
    assert j_hat >= model.jump_rate_for_force_mass_rate(6.44, grid, PAPER.k_act).max() - 1e-12


def test_optimum_is_vectorised():
    j = np.array([0.1, 0.92, 3.0])
    m_opt, f_opt = model.optimal_mass_rate_min_force(j)
    for k in range(3):
        m_single, f_single = model.optimal_mass_rate_min_force(j[k])
        assert_allclose(m_opt[k], m_single, atol=1e-7)
        assert_allclose(f_opt[k], f_single, rtol=1e-12)


def test_force_falls_towards_3_2_kN_as_mass_rate_grows():
    m_hat = np.linspace(0.2, 15.0, 300)
    design = model.design_for_jump_rate(0.92, m_hat, 1.0, PAPER)
    assert np.all(np.diff(design.F) < 0.0)
    # the asymptote of (23) for large m_hat is M g (J + 1), about 3.2e3 N at l = 1 m
    asymptote = design.M[0] * PAPER.g * (0.92 + 1.0)
    assert abs(asymptote - 3.2e3) / 3.2e3 < 0.01
    far = model.design_for_jump_rate(0.92, 30.0, 1.0, PAPER).F
    assert abs(far - asymptote) / asymptote < 1e-3


def test_inverse_questions_agree():
    m_hat = np.linspace(0.2, 20.0, 50)
    f_hat = model.force_mass_rate_for_jump_rate(0.92, m_hat, PAPER.k_act)
    assert_allclose(model.jump_rate_for_force_mass_rate(f_hat, m_hat, PAPER.k_act), 0.92,
                    rtol=1e-12)
    design = model.design_for_force_mass_rate(f_hat, m_hat, 0.3, PAPER)
    assert_allclose(design.J_hat, 0.92, rtol=1e-12)


def test_no_jump_below_point_a():
    # A fixed F_hat cannot lift the body at some m_hat (Fig. 8, point A): J <= 0 there
    m_hat = np.linspace(0.01, 30.0, 3000)
    j_hat = model.jump_rate_for_force_mass_rate(6.44, m_hat, PAPER.k_act)
    assert np.any(j_hat <= 0.0) and np.any(j_hat > 0.0)
    with pytest.raises(Refused) as error:
        model.solve_design(1.0, force_mass_rate=6.44, mass_rate=float(m_hat[j_hat <= 0][-1]))
    assert error.value.field == "force_mass_rate"


@settings(max_examples=300, deadline=None)
@given(j_hat=st.floats(0.01, 10.0), m_hat=st.floats(0.05, 25.0),
       l=st.floats(1e-3, 10.0), k_loa=st.floats(1.0, 100.0), lacc=st.floats(0.1, 2.0),
       e=st.floats(1e9, 1e12))
def test_design_closes(j_hat, m_hat, l, k_loa, lacc, e):
    c = model.Constants(k_loa=k_loa, lacc_ratio=lacc, e=e)
    design, objective = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, c=c)
    assert objective == 0
    # F put back into (20) and (21) gives back J l_acc
    v_acc = model.stroke_velocity(design.F, m_hat, design.M, design.l_acc, c.g)
    h_max = (model.loss_coefficient(m_hat) * v_acc) ** 2 / (2.0 * c.g)
    assert_allclose(h_max, j_hat * lacc * l, rtol=1e-9)
    assert_allclose(design.h_max, j_hat * design.l_acc, rtol=1e-9)
    # masses add up
    assert_allclose(design.m_b + design.m_l, design.M, rtol=1e-12)
    assert_allclose(design.m_fra + design.m_act, design.m_l, rtol=1e-12)
    assert_allclose(design.m_b / design.m_l, m_hat, rtol=1e-12)
    assert_allclose(design.m_act / design.m_fra, design.rho_act, rtol=1e-12)
    # the leg is sized so that its buckling load is the design load
    assert_allclose(design.P_buc, design.P, rtol=1e-9)
    assert all(math.isfinite(v) for v in design.scalar().values())


def test_sweep_of_a_million_designs():
    rng = np.random.default_rng(7)
    j_hat = rng.uniform(0.05, 3.0, 1_000_000)
    m_hat = rng.uniform(0.2, 20.0, 1_000_000)
    l = rng.uniform(0.01, 2.0, 1_000_000)
    design = model.design_for_jump_rate(j_hat, m_hat, l)
    assert design.F.shape == (1_000_000,)
    assert_allclose(design.h_max, j_hat * l, rtol=1e-9)


NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("kwargs, field", [
    (dict(leg_length=NAN, jump_rate=0.92), "leg_length"),
    (dict(leg_length=INF, jump_rate=0.92), "leg_length"),
    (dict(leg_length=0.0, jump_rate=0.92), "leg_length"),
    (dict(leg_length=-1.0, jump_rate=0.92), "leg_length"),
    (dict(leg_length=1.0, jump_rate=NAN), "jump_rate"),
    (dict(leg_length=1.0, jump_rate=-0.5), "jump_rate"),
    (dict(leg_length=1.0, jump_rate=0.0), "jump_rate"),
    (dict(leg_length=1.0, jump_rate=INF), "jump_rate"),
    (dict(leg_length=1.0, jump_rate=0.92, mass_rate=-1.0), "mass_rate"),
    (dict(leg_length=1.0, jump_rate=0.92, mass_rate=NAN), "mass_rate"),
    (dict(leg_length=1.0, jump_rate=0.92, mass_rate=40.0), "mass_rate"),
    (dict(leg_length=1.0, jump_rate=0.92, force_mass_rate=6.0), "jump_rate"),
    (dict(leg_length=1.0, force_mass_rate=0.5, mass_rate=1.9), "force_mass_rate"),
    (dict(leg_length=1.0, jump_rate=0.92, c=model.Constants(e=-1.0)), "constants.e"),
    (dict(leg_length=1.0, jump_rate=0.92, c=model.Constants(k_loa=NAN)), "constants.k_loa"),
    (dict(leg_length=1.0, jump_rate=0.92, c=model.Constants(g=INF)), "constants.g"),
    (dict(leg_length=1e300, jump_rate=0.92), "leg_length"),
])
def test_bad_input_names_the_field(kwargs, field):
    with pytest.raises(Refused) as error:
        model.solve_design(**kwargs)
    assert error.value.field == field
    assert error.value.reason
