"""The leg's loads, and the sizings that answer them: the column's largest loads in the push
and in the two landings (rigid ground, or a foot: a linear spring-damper struck), the strict
leg that carries k_saf times each, the stiffest foot that keeps a braked landing within its
leg, and which limits a design breaks. Pure numpy; model.py builds its designs with these.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from typing import Callable, Union

import numpy as np
import numpy.typing as npt

from jump_design_pkg.errors import Refused

ArrayLike = Union[float, npt.ArrayLike]

# How the leg diameter is chosen (ComputeDesign.srv SIZING_*): `paper`, eq. (13), P_buc =
# k_loa m_b g; `strict`, the smallest d whose P_buc covers k_saf times the largest of the
# design load, the stroke load (the push's) and the braked landing load (docs/model.md).
STRICT_TOLERANCE = 1e-12  # relative change of d at which the strict sizing stops [-]
STRICT_MAX_ITERATIONS = 200  # [-]
# A load margin (P_buc over the load) below 1 by more than this breaks a limit [-]; rounding
# of a margin that strict sizing makes exactly k_saf = 1 must not.
MARGIN_ROUNDING = 1e-9  # [-]
# The loads the leg carries, by the name limits_broken() gives them: (the Design attribute of
# the load, that of its margin P_buc / load, a label).
LEG_LOADS: dict[str, tuple[str, str, str]] = {
    "design": ("P", "margin_design", "design load k_loa m_b g"),
    "stroke": ("P_str", "margin_stroke", "stroke load (the push)"),
    "landing": ("P_land", "margin_landing", "braked landing load"),
}


def as_float(x: ArrayLike):
    """x as float data: a scalar stays a scalar (numpy's 0-d arrays are slow), else an array."""
    if isinstance(x, (float, np.floating)):
        return x
    return np.asarray(x, dtype=float)


def sqrt_or_nan(x):
    """Square root of a float with math (NaN below 0, as numpy gives), of an array with numpy."""
    if isinstance(x, float):
        return math.sqrt(x) if x >= 0.0 else math.nan
    return np.sqrt(x)


# --- The landing on a foot -------------------------------------------------------------------

def contact_stiffness(k_leg: ArrayLike, k_foot: float) -> np.ndarray:
    """Stiffness of the ground contact: the column's, in series with the foot's (0: none) [N/m]."""
    k_leg = as_float(k_leg)
    if k_foot == 0.0:
        return k_leg
    return 1.0 / (1.0 / k_leg + 1.0 / k_foot)


def _impact_peak(mass: float, stiffness: float, zeta: float, speed: float,
                 load: float) -> float:
    """The largest force G = k x + c x' of a linear spring-damper (stiffness k, damping ratio
    zeta on `mass`) struck at `speed` by the mass, pressed by a constant `load`: m x'' = load -
    G, x(0) = 0, x'(0) = speed [N]. With y = x - load/k the motion is the free one, so G -
    load is a sum of two exponentials (or a damped sinusoid); G is largest at the strike (t =
    0) or where dG/dt = 0, which has the closed forms below. Contact is taken to last through
    the peak (G > 0), as it does for the loads here."""
    omega = math.sqrt(stiffness / mass)
    damping = 2.0 * zeta * mass * omega
    y0, v0 = -load / stiffness, speed
    times = [0.0]
    if zeta < 1.0:
        sigma, omega_d = zeta * omega, omega * math.sqrt(1.0 - zeta * zeta)
        a, b = y0, (v0 + sigma * y0) / omega_d
        p = stiffness * a + damping * (omega_d * b - sigma * a)
        q = stiffness * b - damping * (sigma * b + omega_d * a)
        phase = math.atan2(omega_d * q - sigma * p, sigma * q + omega_d * p) % math.pi
        times += [(phase + n * math.pi) / omega_d for n in range(2)]  # the later ones decay

        def force(t: float) -> float:
            w = omega_d * t
            return load + math.exp(-sigma * t) * (p * math.cos(w) + q * math.sin(w))
    elif zeta == 1.0:
        a, b = y0, v0 + omega * y0
        p, q = stiffness * a + damping * (b - omega * a), (stiffness - damping * omega) * b
        if q != 0.0:
            times.append(1.0 / omega - p / q)

        def force(t: float) -> float:
            return load + (p + q * t) * math.exp(-omega * t)
    else:
        root = math.sqrt(zeta * zeta - 1.0)
        l1, l2 = -omega * (zeta - root), -omega * (zeta + root)
        a2 = (v0 - l1 * y0) / (l2 - l1)
        a1 = y0 - a2
        p1, p2 = (stiffness + damping * l1) * a1, (stiffness + damping * l2) * a2
        ratio = -p2 * l2 / (p1 * l1) if p1 != 0.0 else -1.0
        if ratio > 0.0:
            times.append(math.log(ratio) / (l1 - l2))

        def force(t: float) -> float:
            return load + p1 * math.exp(l1 * t) + p2 * math.exp(l2 * t)
    return max(force(t) for t in times if t >= 0.0)


def impact_peak(mass: ArrayLike, stiffness: ArrayLike, zeta: ArrayLike, speed: ArrayLike,
                load: ArrayLike) -> np.ndarray:
    """_impact_peak() of scalars, or elementwise of arrays [N]."""
    args = (mass, stiffness, zeta, speed, load)
    if all(isinstance(x, (float, int)) for x in args):
        return _impact_peak(*map(float, args))
    return np.vectorize(_impact_peak, otypes=[float])(*args)


def leg_loads(k_leg, m_l, m_b, force, v_jum, c):
    """The largest column loads of the push, of a braked landing and of a locked one [N].

    Push: the leg stands on the ground, at rest, and carries the actuator's reaction F at its
    top and the ground's F + m_l g at its foot. Braked landing: the leg strikes at v_jum pressed
    by the brake (F) and its weight; locked: the whole robot strikes as one mass under its
    weight. Without a foot, the column strikes the rigid ground critically damped: the damper
    takes the whole speed at once, 2 v sqrt(k m) -- the peak, since the spring's force grows
    more slowly than the damper's falls at zeta >= 1/2 -- and the rigid ground passes the load
    that presses the leg at once, so it adds in full; the push's load is then F + m_l g. With a
    foot the contact is the pad in series with the column, a linear spring-damper
    (impact_peak): the landings strike it; the push steps its load from the crouched robot's
    weight M g by F - m_b g, which it overshoots (by e^-2 of the step at zeta = 1).
    """
    m_total = m_b + m_l
    quasi_static = force + m_l * c.g
    if c.k_foot == 0.0:
        braked = 2.0 * v_jum * sqrt_or_nan(k_leg * m_l) + quasi_static
        locked = 2.0 * v_jum * sqrt_or_nan(k_leg * m_total) + m_total * c.g
        return quasi_static, braked, locked
    k = contact_stiffness(k_leg, c.k_foot)
    at_rest = 0.0 if isinstance(v_jum, float) else np.zeros(np.shape(v_jum))  # even if no lift
    stroke = m_total * c.g + impact_peak(m_l, k, c.zeta_foot, at_rest, force - m_b * c.g)
    return (stroke, impact_peak(m_l, k, c.zeta_foot, v_jum, quasi_static),
            impact_peak(m_total, k, c.zeta_foot, v_jum, m_total * c.g))


def strictly_sized(make: Callable[[float], object]):
    """The design make(d_scale) with the smallest leg whose P_buc covers k_saf times its
    design load, its stroke load and its braked landing load: a fixed point in d, as d
    changes the masses, F and every load. P_buc grows as d^4 and, with F following the masses
    (J^ or F^ given), each load as d^2, so the step d <- d (k_saf max load / P_buc)^(1/3)
    shrinks the error of log d by 3 each time (a foot's stiffness would make the loads grow
    more slowly, which the same step also brings in); it stops when d moves by less than
    STRICT_TOLERANCE. Raises Refused where it does not settle."""
    scale, design = 1.0, make(1.0)
    for _ in range(STRICT_MAX_ITERATIONS):
        loads = [float(getattr(design, load)) for load, _, _ in LEG_LOADS.values()]
        if not all(math.isfinite(load) for load in loads):
            break  # no lift-off, no landing load: nothing to size for
        step = (design.constants.k_saf * max(loads) / float(design.P_buc)) ** (1.0 / 3.0)
        if not (math.isfinite(step) and step > 0.0):
            break
        scale *= step
        design = make(scale)
        if abs(step - 1.0) <= STRICT_TOLERANCE:
            return dataclasses.replace(_covering(make, scale, design), sizing="strict")
    raise Refused("sizing", "strict: no leg diameter covers the loads (the fixed point "
                      f"in d did not settle in {STRICT_MAX_ITERATIONS} steps)")


def _covering(make: Callable[[float], object], scale: float, design):
    """The fixed point's design, its leg widened where rounding left it a hair short of the
    loads (a margin of 0.99999999999946 k_saf was seen): a sizing that says it covers a load
    must, so the smallest margin is at least k_saf. The margin grows as d^2, and each step
    widens d by a little more than the shortfall's square root."""
    for _ in range(STRICT_MAX_ITERATIONS):
        smallest = min(float(getattr(design, margin)) for _, margin, _ in LEG_LOADS.values())
        short = design.constants.k_saf / smallest
        if short <= 1.0:
            return design
        scale *= math.sqrt(short) * (1.0 + 4.0 * sys.float_info.epsilon)
        design = make(scale)
    raise Refused("sizing", "strict: no leg diameter covers the loads (it did not reach "
                            f"k_saf in {STRICT_MAX_ITERATIONS} steps)")


# The stiffest-foot solve: the feet it tries, as multiples of the leg's axial stiffness, and how
# closely it brackets the answer (relative, in k_foot) [-].
FOOT_SEARCH_RANGE = (1e-9, 1e6)  # [k_leg]
FOOT_TOLERANCE = 1e-12  # [-]


def stiffest_foot(make: Callable[[object], object], c) -> float:
    """The stiffest foot k_foot [N/m] under which the braked landing load of the design
    make(constants) stays within P_buc / k_saf; 0 when the leg holds on rigid ground, no foot
    needed. The landing load grows with the foot's stiffness and P_buc does not depend on it,
    so bisection on log k_foot within FOOT_SEARCH_RANGE of the leg's stiffness. Raises
    Refused where even the softest foot there breaks the leg (the load pressing the leg
    alone, F + m_l g, is too much for it)."""
    rigid = make(dataclasses.replace(c, k_foot=0.0))
    target = float(rigid.P_buc) / c.k_saf

    def holds(k_foot: float) -> bool:
        return float(make(dataclasses.replace(c, k_foot=k_foot)).P_land) <= target

    if float(rigid.P_land) <= target:
        return 0.0
    k_leg = float(rigid.k_leg)
    lo, hi = (bound * k_leg for bound in FOOT_SEARCH_RANGE)
    if not holds(lo):
        softest = make(dataclasses.replace(c, k_foot=lo))
        raise Refused("solve_foot", (
            f"no foot keeps the braked landing within P_buc / k_saf = {target:.4g} N: a pad "
            f"{FOOT_SEARCH_RANGE[0]:g} times as stiff as the leg still gives "
            f"{float(softest.P_land):.4g} N (the load pressing the leg as it lands, F + m_l g "
            f"= {float(rigid.F) + float(rigid.m_l) * c.g:.4g} N, rings even the softest pad "
            "above that)"))
    if holds(hi):
        # Rigid ground fails only by the load it passes at once (F + m_l g), which a pad, a
        # spring, takes up gradually: a pad as stiff as this, no softer than the column, holds.
        return hi
    while hi / lo - 1.0 > FOOT_TOLERANCE:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    return lo


def is_strictly_sized(design) -> bool:
    """Whether a scalar design's leg is the strict one: its smallest margin is k_saf, to the
    strict sizing's tolerance."""
    smallest = min(float(getattr(design, margin)) for _, margin, _ in LEG_LOADS.values())
    return abs(smallest / design.constants.k_saf - 1.0) <= MARGIN_ROUNDING


def limits_broken(design) -> list[str]:
    """Which loads of a scalar design exceed the leg's buckling load (LEG_LOADS names)."""
    return [name for name, (_, margin, _) in LEG_LOADS.items()
            if float(getattr(design, margin)) < 1.0 - MARGIN_ROUNDING]
