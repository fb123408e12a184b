"""A design whose figures contradict each other is caught by name; the library's own designs
agree with themselves over the range."""

import itertools
import math

import pytest

from jump_design_pkg import model
from jump_sim_pkg.core import consistency


def report(l=0.1, j_hat=0.92, m_hat=1.9) -> dict:
    design, objective = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)
    return model.design_report(design, objective, "x")


@pytest.mark.parametrize("l, m_hat, j_hat", itertools.product([0.01, 2.0], [0.2, 20.0],
                                                               [0.05, 3.0]))
def test_the_library_s_designs_agree_with_themselves(l, m_hat, j_hat):
    fresh, reason = consistency.check(report(l, j_hat, m_hat))
    assert reason == ""
    assert fresh["h_max"] == pytest.approx(report(l, j_hat, m_hat)["h_max"], rel=1e-12)


@pytest.mark.parametrize("key, value, field", [
    ("M", 100.0, "total_mass"),  # times 100
    ("d", 1e-300, "leg_diameter"),
    ("P_buc", math.inf, "buckling_load"),
    ("h_max", 2.0, "predicted_h_max"),
    ("m_hat", -5.0, "mass_rate"),
])
def test_a_self_contradicting_design_is_named(key, value, field):
    design = report()
    design[key] = value if key not in ("M",) else design[key] * value
    _, reason = consistency.check(design)
    assert field in reason, reason


@pytest.mark.parametrize("l, j_hat, m_hat", [(0.01, 3.0, 0.2), (1.0, 0.05, 20.0)])
def test_a_strictly_sized_design_agrees_with_itself_and_not_when_called_paper(l, j_hat, m_hat):
    design, objective = model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat, sizing="strict")
    strict = model.design_report(design, objective, "x")
    assert consistency.check(strict)[1] == ""
    paper = model.design_report(model.solve_design(l, jump_rate=j_hat, mass_rate=m_hat)[0],
                                     objective, "x")
    _, reason = consistency.check({**paper, "sizing": "strict"})  # self-consistent, not strict
    assert "leg_diameter" in reason, reason
    _, reason = consistency.check({**strict, "sizing": "paper"})
    assert "leg_diameter" in reason, reason  # its leg is not eq. (13)'s
    _, reason = consistency.check({**strict, "sizing": "loose"})
    assert "sizing" in reason, reason
