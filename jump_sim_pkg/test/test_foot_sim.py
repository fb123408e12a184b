"""The foot in MuJoCo against the design library's closed forms (plain pytest, no ROS): the
landing loads of both landing modes and the push's load, for three foot stiffnesses over the
range; the stiffest foot holding the simulated landing within P_buc."""

import dataclasses
import itertools

import pytest

from jump_design_pkg import model
from jump_sim_pkg.core.jump import Landing, SimConfig, Status, run_jump
from jump_sim_pkg.core.robot import RobotSpec

# Feet as stiff as the leg, a tenth and a thirtieth of it: the landing loads are within 1.3 % of
# their predictions there (bench/foot.py); softer feet take so much of the push's energy that
# the lift-off, and the landing with it, come out lower than the paper's (21) says
# (docs/model.md).
RATIOS = (1.0, 0.1, 1.0 / 30.0)  # k_foot / k_leg [-]
DESIGNS = list(itertools.product([0.01, 0.1, 2.0], [0.2, 1.9, 20.0], [0.05, 0.92, 3.0]))


def _on_a_foot(l: float, m_hat: float, ratio: float, j_hat: float = 0.92) -> model.Design:
    rigid = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0]
    c = dataclasses.replace(rigid.constants, k_foot=ratio * float(rigid.k_leg))
    return model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, c=c)[0]


@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("l, m_hat, j_hat", DESIGNS)
def test_landing_loads_on_a_foot_are_the_library_s_within_2_percent(l, m_hat, j_hat, ratio):
    design = _on_a_foot(l, m_hat, ratio, j_hat)
    for landing, predicted in ((Landing.BRAKE, design.P_land),
                               (Landing.LOCKED, design.P_land_locked)):
        out = run_jump(RobotSpec.of_design(design),
                       SimConfig(landing=landing, sample_period=0.0))
        assert out.status == Status.OK, out.message
        assert out.contact_stiffness == pytest.approx(float(design.k_contact), rel=1e-12)
        assert out.peak_leg_load_landing == pytest.approx(float(predicted), rel=0.02), landing
        # the push's load with its overshoot: within 2 % on the softer feet; a foot as stiff
        # as the leg rings less than the step the library assumes (the body leaves its stop
        # spring no faster than the pad takes the load), within the monitor's 15 %
        push_tolerance = 0.02 if ratio < 1.0 else 0.15
        assert out.peak_leg_load_stroke == pytest.approx(float(design.P_str),
                                                         rel=push_tolerance)


def test_the_stiffest_foot_holds_the_simulated_landing_within_p_buc():
    # the paper's example at 0.1 m lands at 157 P_buc on rigid ground
    rigid = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9)[0]
    footed = model.solve_design(0.1, jump_rate=0.92, mass_rate=1.9, solve_foot=True)[0]
    config = SimConfig(landing=Landing.BRAKE, sample_period=0.0)
    on_rigid = run_jump(RobotSpec.of_design(rigid), config)
    on_foot = run_jump(RobotSpec.of_design(footed), config)
    assert on_rigid.status == on_foot.status == Status.OK
    assert on_rigid.peak_leg_load_landing > 100.0 * float(rigid.P_buc)
    # within P_buc, and near it: the stiffest foot leaves little to spare
    assert 0.9 < on_foot.peak_leg_load_landing / float(footed.P_buc) <= 1.0


@pytest.mark.parametrize("zeta, ratio", [(3.0, 1.0), (3.0, 0.1), (0.3, 0.1)])
@pytest.mark.parametrize("l, m_hat", [(0.1, 1.9), (0.1, 20.0), (2.0, 20.0)])
def test_a_damped_or_ringing_pad_lands_as_the_library_says(l, m_hat, zeta, ratio):
    # A heavily damped pad shortens MuJoCo's time constant of the contact, most under a heavy
    # body (the held robot's), which the timestep must resolve (simulation._foot_time); an
    # underdamped one peaks after the strike, not at it (model.impact_peak)
    rigid = model.solve_design(l, jump_rate=0.92, mass_rate=m_hat)[0]
    c = dataclasses.replace(rigid.constants, k_foot=ratio * float(rigid.k_leg),
                            zeta_foot=zeta)
    design = model.solve_design(l, jump_rate=0.92, mass_rate=m_hat, c=c)[0]
    for landing, predicted in ((Landing.BRAKE, design.P_land),
                               (Landing.LOCKED, design.P_land_locked)):
        out = run_jump(RobotSpec.of_design(design),
                       SimConfig(landing=landing, sample_period=0.0))
        assert out.status == Status.OK, out.message
        assert out.peak_leg_load_landing == pytest.approx(float(predicted), rel=0.02), landing
        assert out.peak_leg_load_stroke == pytest.approx(float(design.P_str), rel=0.02)
