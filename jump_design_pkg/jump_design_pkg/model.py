"""The two-mass jumping robot design model: paper eqs. (4)-(23), pure numpy, no ROS.

Every public function takes scalars or numpy arrays (broadcast together) and returns numpy
arrays, so a sweep over millions of designs is one call; for Python-float input it returns
floats, computed with `math` (numpy's scalar arithmetic is several times slower, and the
service answers one design at a time). The equations follow
``docs/model.md`` (one consistent reading of the printed paper); equation numbers are the paper's.
Units are SI throughout.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Callable, Union

import numpy as np
import numpy.typing as npt

from jump_design_pkg import quantities
from jump_design_pkg.quantities import SIZINGS  # noqa: F401 - the model's name for them

ArrayLike = Union[float, npt.ArrayLike]

STANDARD_GRAVITY = 9.80665  # [m/s^2]


@dataclasses.dataclass(frozen=True)
class Constants:
    """Design constants of the model; defaults are the paper's Table II."""

    k_loa: float = 20.0  # load factor: P = k_loa * m_b * g [-]
    k_act: float = 1000.0  # designer's actuator constant, eq. (17) [-]
    n: float = 0.25  # Euler buckling end-fixity coefficient [-]
    rho_fra: float = 2700.0  # frame density (aluminium) [kg/m^3]
    e: float = 6.9e11  # Young's modulus as printed in Table II [N/m^2]
    lacc_ratio: float = 1.0  # l_acc / l [-]
    g: float = STANDARD_GRAVITY  # gravitational acceleration [m/s^2]
    k_saf: float = 1.0  # strict sizing: P_buc >= k_saf times each load the leg carries [-]
    k_foot: float = 0.0  # stiffness of a pad under the foot, in series with the leg [N/m]; 0: none
    zeta_foot: float = 1.0  # damping ratio of the foot's ground contact, on the striking mass [-]


# Admissible ranges of the constants, inclusive, used by the node's parameter descriptors and by
# request validation. Wide on purpose: they only refuse values that make the model meaningless.
CONSTANT_RANGES: dict[str, tuple[float, float]] = {
    "k_loa": (1e-3, 1e6),
    "k_act": (1e-3, 1e12),
    "n": (1e-3, 1e2),
    "rho_fra": (1.0, 1e5),
    "e": (1e3, 1e15),
    "lacc_ratio": (1e-3, 1e2),
    "g": (1e-3, 1e3),
    "k_saf": (1e-3, 1e6),
    "k_foot": (0.0, 1e18),  # 0 = no foot
    "zeta_foot": (1e-2, 1e2),
}

CONSTANT_DESCRIPTIONS: dict[str, str] = {
    "k_loa": "load factor, design load P = k_loa*m_b*g (weight magnification x safety factor) [-]",
    "k_act": "designer's actuator constant of eq. (17); needs m_hat*(m_hat+1) < k_act [-]",
    "n": "end-fixity coefficient of Euler buckling of the leg [-]",
    "rho_fra": "frame density [kg/m^3]",
    "e": "Young's modulus of the frame [N/m^2] (Table II prints 6.9e11)",
    "lacc_ratio": "acceleration distance over leg length, l_acc/l [-]",
    "g": "gravitational acceleration [m/s^2]",
    "k_saf": "safety factor of strict sizing: P_buc >= k_saf * each load on the leg [-]",
    "k_foot": "stiffness of a compliant pad under the foot, in series with the leg's axial "
              "stiffness [N/m]; 0 = no foot (the leg strikes rigid ground)",
    "zeta_foot": "damping ratio of the foot's ground contact on the mass that strikes it [-]",
}

# Constants whose 0 means "none" (no foot) rather than a value out of range; any other value
# of theirs must lie in OPTIONAL_RANGES (the parameter descriptors take 0 too).
OPTIONAL_CONSTANTS = quantities.OPTIONAL_CONSTANTS
OPTIONAL_RANGES: dict[str, tuple[float, float]] = {"k_foot": (1e-9, 1e18)}  # [N/m]

LEG_LENGTH_RANGE = (1e-6, 1e3)  # [m]
MASS_RATE_RANGE = (1e-6, 1e6)  # [-], further bounded by k_act
JUMP_RATE_RANGE = (1e-9, 1e6)  # [-]
FORCE_MASS_RATE_RANGE = (1e-9, 1e12)  # [-]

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

OPTIMUM_TOLERANCE = 1e-9  # bracket width on m_hat at which the optimum search stops [-]


def _as_float(x: ArrayLike):
    """x as float data: a scalar stays a scalar (numpy's 0-d arrays are slow), else an array."""
    if isinstance(x, (float, np.floating)):
        return x
    return np.asarray(x, dtype=float)


def _sqrt(x):
    """Square root of a float with math (NaN below 0, as numpy gives), of an array with numpy."""
    if isinstance(x, float):
        return math.sqrt(x) if x >= 0.0 else math.nan
    return np.sqrt(x)


class DesignError(ValueError):
    """A design request that the model cannot answer; names the field and the reason."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason


# --- Mass estimation (9)-(17) ---------------------------------------------------------------

def actuator_mass_ratio(m_hat: ArrayLike, k_act: ArrayLike) -> np.ndarray:
    """Eq. (17): rho_act = m_act/m_fra = sqrt(k_act / (m_hat (m_hat+1))) - 1 [-]."""
    m_hat = _as_float(m_hat)
    return _sqrt(k_act / (m_hat * (m_hat + 1.0))) - 1.0


def max_mass_rate(k_act: ArrayLike) -> np.ndarray:
    """The m_hat at which rho_act reaches 0, root of m_hat (m_hat+1) = k_act [-]."""
    return 0.5 * (_sqrt(1.0 + 4.0 * _as_float(k_act)) - 1.0)


def leg_diameter(m_hat: ArrayLike, l: ArrayLike, c: Constants = Constants()) -> np.ndarray:
    """Eq. (13): leg diameter at which Euler buckling load equals the design load [m]."""
    m_hat = _as_float(m_hat)
    rho_act = actuator_mass_ratio(m_hat, c.k_act)
    return _sqrt(64.0 * m_hat * c.k_loa * c.rho_fra * c.g * (rho_act + 1.0)
                   * _as_float(l) ** 3 / (c.n * math.pi ** 2 * c.e))


def total_mass(m_hat: ArrayLike, l: ArrayLike, c: Constants = Constants()) -> np.ndarray:
    """Eqs. (14)(15): M = 64 C k_loa rho_fra^2 g (rho_act+1)^2 l^4 / (n pi E) [kg]."""
    m_hat = _as_float(m_hat)
    rho_act = actuator_mass_ratio(m_hat, c.k_act)
    return (64.0 * m_hat * (m_hat + 1.0) * c.k_loa * c.rho_fra ** 2 * c.g * (rho_act + 1.0) ** 2
            * _as_float(l) ** 4 / (c.n * math.pi * c.e))


def buckling_load(d: ArrayLike, l: ArrayLike, c: Constants = Constants()) -> np.ndarray:
    """Eq. (11): P_buc = n pi^2 E I / l^2 with I = pi d^4 / 64 [N]."""
    second_moment = math.pi * _as_float(d) ** 4 / 64.0
    return c.n * math.pi ** 2 * c.e * second_moment / _as_float(l) ** 2


# --- Jumping force mass rate (18)-(23) -------------------------------------------------------

def loss_coefficient(m_hat: ArrayLike) -> np.ndarray:
    """Eq. (19): e_los = m_hat / (m_hat + 1), velocity ratio of the inelastic catch [-]."""
    m_hat = _as_float(m_hat)
    return m_hat / (m_hat + 1.0)


def force_for_jump_rate(j_hat: ArrayLike, m_hat: ArrayLike, m_total: ArrayLike,
                        g: float = STANDARD_GRAVITY) -> np.ndarray:
    """Eq. (23): F = M g (J (m+1)^2 + m^2) / (m^2 + m), the force that reaches J [N]."""
    m_hat = _as_float(m_hat)
    return (_as_float(m_total) * g
            * (_as_float(j_hat) * (m_hat + 1.0) ** 2 + m_hat ** 2)
            / (m_hat ** 2 + m_hat))


def jump_rate_for_force(force: ArrayLike, m_hat: ArrayLike, m_total: ArrayLike,
                        g: float = STANDARD_GRAVITY) -> np.ndarray:
    """Eq. (22): J = (F (m^2+m) - M g m^2) / (M g (m+1)^2); may be <= 0 (no jump) [-]."""
    m_hat = _as_float(m_hat)
    weight = _as_float(m_total) * g
    return ((_as_float(force) * (m_hat ** 2 + m_hat) - weight * m_hat ** 2)
            / (weight * (m_hat + 1.0) ** 2))


def force_mass_rate_for_jump_rate(j_hat: ArrayLike, m_hat: ArrayLike,
                                  k_act: ArrayLike) -> np.ndarray:
    """Eq. (23) over m_act g: F_hat = (rho_act+1)(J (m+1)^2 + m^2) / (rho_act m) [-].

    Independent of l and M: the reason F_hat is the same at every leg length.
    """
    m_hat = _as_float(m_hat)
    rho_act = actuator_mass_ratio(m_hat, k_act)
    return ((rho_act + 1.0) * (_as_float(j_hat) * (m_hat + 1.0) ** 2 + m_hat ** 2)
            / (rho_act * m_hat))


def jump_rate_for_force_mass_rate(f_hat: ArrayLike, m_hat: ArrayLike,
                                  k_act: ArrayLike) -> np.ndarray:
    """Eq. (22) with F = F_hat m_act g: the J a given F_hat reaches; <= 0 means no jump [-]."""
    m_hat = _as_float(m_hat)
    rho_act = actuator_mass_ratio(m_hat, k_act)
    return ((_as_float(f_hat) * rho_act * m_hat / (rho_act + 1.0) - m_hat ** 2)
            / (m_hat + 1.0) ** 2)


def stroke_velocity(force: ArrayLike, m_hat: ArrayLike, m_total: ArrayLike, l_acc: ArrayLike,
                    g: float = STANDARD_GRAVITY) -> np.ndarray:
    """Eq. (20): v_acc = sqrt(2 l_acc (F (m+1) - m M g) / (m M)); NaN where it cannot lift [m/s]."""
    m_hat = _as_float(m_hat)
    m_total = _as_float(m_total)
    net = 2.0 * _as_float(l_acc) * (_as_float(force) * (m_hat + 1.0)
                                                   - m_hat * m_total * g) / (m_hat * m_total)
    if isinstance(net, float):
        return _sqrt(net) if net > 0.0 else math.nan
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.where(net > 0.0, net, np.nan))


# --- The landing on a foot -------------------------------------------------------------------

def contact_stiffness(k_leg: ArrayLike, k_foot: float) -> np.ndarray:
    """Stiffness of the ground contact: the column's, in series with the foot's (0: none) [N/m]."""
    k_leg = _as_float(k_leg)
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


def leg_loads(k_leg, m_l, m_b, force, v_jum, c: Constants):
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
        braked = 2.0 * v_jum * _sqrt(k_leg * m_l) + quasi_static
        locked = 2.0 * v_jum * _sqrt(k_leg * m_total) + m_total * c.g
        return quasi_static, braked, locked
    k = contact_stiffness(k_leg, c.k_foot)
    at_rest = 0.0 if isinstance(v_jum, float) else np.zeros(np.shape(v_jum))  # even if no lift
    stroke = m_total * c.g + impact_peak(m_l, k, c.zeta_foot, at_rest, force - m_b * c.g)
    return (stroke, impact_peak(m_l, k, c.zeta_foot, v_jum, quasi_static),
            impact_peak(m_total, k, c.zeta_foot, v_jum, m_total * c.g))


# --- Optimal mass rate (Figs. 7 and 8) -------------------------------------------------------

def _golden_section_min(objective, lower: np.ndarray, upper: np.ndarray,
                        tol: float) -> np.ndarray:
    """Vectorised golden-section search for the minimiser of a unimodal objective on [lo, up]."""
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    lo, up = np.array(lower, dtype=float), np.array(upper, dtype=float)
    x1, x2 = up - ratio * (up - lo), lo + ratio * (up - lo)
    f1, f2 = objective(x1), objective(x2)
    for _ in range(300):
        if np.all(up - lo <= tol * np.maximum(1.0, np.abs(lo))):
            break
        left = f1 < f2  # the minimum lies in [lo, x2]
        lo, up = np.where(left, lo, x1), np.where(left, x2, up)
        x1, x2 = (np.where(left, up - ratio * (up - lo), x2),
                  np.where(left, x1, lo + ratio * (up - lo)))
        f_new = objective(np.where(left, x1, x2))  # one evaluation per iteration
        f1, f2 = np.where(left, f_new, f2), np.where(left, f1, f_new)
    return 0.5 * (lo + up)


def _search_bounds(k_act: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    m_max = max_mass_rate(k_act)
    return np.full_like(m_max, 1e-9), m_max * (1.0 - 1e-12)


def optimal_mass_rate_min_force(j_hat: ArrayLike, k_act: ArrayLike = Constants.k_act,
                                tol: float = OPTIMUM_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """The m_hat minimising F_hat at a given J (paper Fig. 7); returns (m_hat, F_hat there)."""
    j_hat, k_act = np.broadcast_arrays(_as_float(j_hat),
                                       _as_float(k_act))
    lo, up = _search_bounds(k_act)
    best = _golden_section_min(lambda m: force_mass_rate_for_jump_rate(j_hat, m, k_act),
                               lo, up, tol)
    return best, force_mass_rate_for_jump_rate(j_hat, best, k_act)


def optimal_mass_rate_max_jump(f_hat: ArrayLike, k_act: ArrayLike = Constants.k_act,
                               tol: float = OPTIMUM_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """The m_hat maximising J at a given F_hat (paper Fig. 8); returns (m_hat, J there)."""
    f_hat, k_act = np.broadcast_arrays(_as_float(f_hat),
                                       _as_float(k_act))
    lo, up = _search_bounds(k_act)
    best = _golden_section_min(lambda m: -jump_rate_for_force_mass_rate(f_hat, m, k_act),
                               lo, up, tol)
    return best, jump_rate_for_force_mass_rate(f_hat, best, k_act)


# --- The whole design --------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Design:
    """Every derived quantity of one design (or of a broadcast array of designs), SI units."""

    J_hat: np.ndarray  # jump rate J = h_max / l_acc [-]
    m_hat: np.ndarray  # mass rate m_b / m_l [-]
    l: np.ndarray  # leg length [m]
    l_acc: np.ndarray  # acceleration distance (stroke) [m]
    rho_act: np.ndarray  # m_act / m_fra [-]
    d: np.ndarray  # leg diameter [m]
    m_b: np.ndarray  # body mass [kg]
    m_l: np.ndarray  # leg mass [kg]
    m_fra: np.ndarray  # frame mass [kg]
    m_act: np.ndarray  # actuator mass [kg]
    M: np.ndarray  # total mass [kg]
    F: np.ndarray  # actuator force [N]
    F_hat: np.ndarray  # jumping force mass rate F/(m_act g) [-]
    e_los: np.ndarray  # velocity ratio at the catch [-]
    v_acc: np.ndarray  # body speed at stroke end [m/s]
    v_jum: np.ndarray  # lift-off speed [m/s]
    h_max: np.ndarray  # predicted rise of the centre of mass [m]
    P: np.ndarray  # design load k_loa m_b g [N]
    P_buc: np.ndarray  # Euler buckling load of the leg [N]
    P_str: np.ndarray  # stroke load: the column's largest load during the push (leg_loads) [N]
    P_land: np.ndarray  # braked landing load, the leg striking (leg_loads) [N]
    P_land_locked: np.ndarray  # locked landing load, the whole robot striking [N]
    margin_design: np.ndarray  # P_buc / P [-]
    margin_stroke: np.ndarray  # P_buc / P_str [-]
    margin_landing: np.ndarray  # P_buc / P_land [-]
    margin_landing_locked: np.ndarray  # P_buc / P_land_locked [-]
    k_leg: np.ndarray  # axial stiffness of the leg column E A / l [N/m]
    k_contact: np.ndarray  # stiffness of the ground contact, the leg in series with the foot [N/m]
    t_acc: np.ndarray  # stroke time [s]
    power_peak: np.ndarray  # F v_acc [W]
    energy: np.ndarray  # F l_acc [J]
    specific_power: np.ndarray  # power_peak / m_act [W/kg]
    constants: Constants
    sizing: str = "paper"  # how d was chosen, one of SIZINGS

    def scalar(self) -> dict[str, float]:
        """The design as a flat dict of Python floats (for a single design)."""
        return {name: float(getattr(self, name)) for name in DESIGN_QUANTITIES}


# The numeric fields of Design, in order (everything but the constants and the sizing).
DESIGN_QUANTITIES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Design)
                                           if f.name not in ("constants", "sizing"))


def design_from_force(force: ArrayLike, m_hat: ArrayLike, l: ArrayLike,
                      c: Constants = Constants(), d_scale: ArrayLike = 1.0) -> Design:
    """All derived quantities of the robot of leg length l, mass rate m_hat and force F, its
    leg d_scale times the diameter of eq. (13) (1: the paper's sizing)."""
    m_hat = _as_float(m_hat)
    l = _as_float(l)
    force = _as_float(force)
    rho_act = actuator_mass_ratio(m_hat, c.k_act)
    d = leg_diameter(m_hat, l, c) * _as_float(d_scale)
    m_l = math.pi * l * d ** 2 * c.rho_fra * (rho_act + 1.0)  # eq. (9), as printed
    m_b = m_hat * m_l  # eq. (10)
    m_fra = m_l / (rho_act + 1.0)
    m_act = rho_act * m_fra
    m_total = m_b + m_l
    l_acc = c.lacc_ratio * l
    e_los = loss_coefficient(m_hat)
    v_acc = stroke_velocity(force, m_hat, m_total, l_acc, c.g)
    v_jum = e_los * v_acc
    accel = (force - m_b * c.g) / m_b
    power_peak = force * v_acc
    design_load, p_buc = c.k_loa * m_b * c.g, buckling_load(d, l, c)
    k_leg = c.e * (math.pi * d ** 2 / 4.0) / l
    stroke_load, landing_load, locked_load = leg_loads(k_leg, m_l, m_b, force, v_jum, c)
    return Design(
        J_hat=jump_rate_for_force(force, m_hat, m_total, c.g), m_hat=m_hat, l=l, l_acc=l_acc,
        rho_act=rho_act, d=d, m_b=m_b, m_l=m_l, m_fra=m_fra, m_act=m_act, M=m_total, F=force,
        F_hat=force / (m_act * c.g), e_los=e_los, v_acc=v_acc, v_jum=v_jum,
        h_max=v_jum ** 2 / (2.0 * c.g), P=design_load, P_buc=p_buc, P_str=stroke_load,
        P_land=landing_load, P_land_locked=locked_load, margin_design=p_buc / design_load,
        margin_stroke=p_buc / stroke_load, margin_landing=p_buc / landing_load,
        margin_landing_locked=p_buc / locked_load,
        k_leg=k_leg, k_contact=contact_stiffness(k_leg, c.k_foot), t_acc=v_acc / accel, power_peak=power_peak,
        energy=force * l_acc, specific_power=power_peak / m_act, constants=c)


def design_for_jump_rate(j_hat: ArrayLike, m_hat: ArrayLike, l: ArrayLike,
                         c: Constants = Constants(), d_scale: ArrayLike = 1.0) -> Design:
    """The robot of leg length l and mass rate m_hat that jumps J times its stroke (23); its
    leg d_scale times eq. (13)'s diameter (every mass scales with d^2)."""
    m_total = total_mass(m_hat, l, c) * _as_float(d_scale) ** 2
    return design_from_force(force_for_jump_rate(j_hat, m_hat, m_total, c.g), m_hat, l, c,
                             d_scale)


def design_for_force_mass_rate(f_hat: ArrayLike, m_hat: ArrayLike, l: ArrayLike,
                               c: Constants = Constants(), d_scale: ArrayLike = 1.0) -> Design:
    """The robot of leg length l and mass rate m_hat whose actuator has F_hat (22); its leg
    d_scale times eq. (13)'s diameter."""
    m_hat = _as_float(m_hat)
    rho_act = actuator_mass_ratio(m_hat, c.k_act)
    m_act = (rho_act * total_mass(m_hat, l, c) * _as_float(d_scale) ** 2
             / ((rho_act + 1.0) * (m_hat + 1.0)))
    return design_from_force(_as_float(f_hat) * m_act * c.g, m_hat, l, c, d_scale)


def strictly_sized(make: Callable[[float], Design]) -> Design:
    """The design make(d_scale) with the smallest leg whose P_buc covers k_saf times its
    design load, its stroke load and its braked landing load: a fixed point in d, as d
    changes the masses, F and every load. P_buc grows as d^4 and, with F following the masses
    (J^ or F^ given), each load as d^2, so the step d <- d (k_saf max load / P_buc)^(1/3)
    shrinks the error of log d by 3 each time (a foot's stiffness would make the loads grow
    more slowly, which the same step also brings in); it stops when d moves by less than
    STRICT_TOLERANCE. Raises DesignError where it does not settle."""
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
            return dataclasses.replace(design, sizing="strict")
    raise DesignError("sizing", "strict: no leg diameter covers the loads (the fixed point "
                      f"in d did not settle in {STRICT_MAX_ITERATIONS} steps)")


# The stiffest-foot solve: the feet it tries, as multiples of the leg's axial stiffness, and how
# closely it brackets the answer (relative, in k_foot) [-].
FOOT_SEARCH_RANGE = (1e-9, 1e6)  # [k_leg]
FOOT_TOLERANCE = 1e-12  # [-]


def stiffest_foot(make: Callable[[Constants], Design], c: Constants) -> float:
    """The stiffest foot k_foot [N/m] under which the braked landing load of the design
    make(constants) stays within P_buc / k_saf; 0 when the leg holds on rigid ground, no foot
    needed. The landing load grows with the foot's stiffness and P_buc does not depend on it,
    so bisection on log k_foot within FOOT_SEARCH_RANGE of the leg's stiffness. Raises
    DesignError where even the softest foot there breaks the leg (the load pressing the leg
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
        raise DesignError("solve_foot", (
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


def sizing_name(index: int) -> str:
    """The SIZINGS name of a message's sizing field (ComputeDesign.Request.SIZING_*)."""
    if not 0 <= index < len(SIZINGS):
        raise DesignError("sizing", "must be one of " + ", ".join(
            f"{i} ({name})" for i, name in enumerate(SIZINGS)) + f", got {index}")
    return SIZINGS[index]


def is_strictly_sized(design: Design) -> bool:
    """Whether a scalar design's leg is the strict one: its smallest margin is k_saf, to the
    strict sizing's tolerance."""
    smallest = min(float(getattr(design, margin)) for _, margin, _ in LEG_LOADS.values())
    return abs(smallest / design.constants.k_saf - 1.0) <= MARGIN_ROUNDING


def limits_broken(design: Design) -> list[str]:
    """Which loads of a scalar design exceed the leg's buckling load (LEG_LOADS names)."""
    return [name for name, (_, margin, _) in LEG_LOADS.items()
            if float(getattr(design, margin)) < 1.0 - MARGIN_ROUNDING]


# --- One validated design, as the service answers it ----------------------------------------

def _check_positive_finite(field: str, value: float, bounds: tuple[float, float]) -> None:
    if not math.isfinite(value):
        raise DesignError(field, f"must be a finite number, got {value!r}")
    if value <= 0.0:
        raise DesignError(field, f"must be > 0, got {value!r}")
    lo, hi = bounds
    if not lo <= value <= hi:
        raise DesignError(field, f"must lie in [{lo:g}, {hi:g}], got {value!r}")


def check_constants(c: Constants) -> None:
    """Raise DesignError naming the first constant that is not finite, positive and in range."""
    for name, bounds in CONSTANT_RANGES.items():
        if name in OPTIONAL_CONSTANTS and getattr(c, name) == 0.0:
            continue
        _check_positive_finite(f"constants.{name}", getattr(c, name),
                               OPTIONAL_RANGES.get(name, bounds))


def solve_design(leg_length: float, jump_rate: float = 0.0, mass_rate: float = 0.0,
                 force_mass_rate: float = 0.0, c: Constants = Constants(),
                 sizing: str = "paper", solve_foot: bool = False) -> tuple[Design, int]:
    """Validate one design request and answer it; returns (design, objective).

    Exactly one of jump_rate (J to reach) and force_mass_rate (F_hat available) is > 0.
    mass_rate 0 chooses the optimum: min F_hat at that J, or max J at that F_hat. objective is
    0 (m_hat given), 1 (min F_hat) or 2 (max J), as in ComputeDesign.srv. sizing is one of
    SIZINGS; the optimum m_hat is the paper's (strict sizing scales every mass and F alike, so
    F_hat and J at a given m_hat do not change). solve_foot: replace c.k_foot by the stiffest
    foot that keeps the braked landing within P_buc / k_saf for the paper's leg
    (stiffest_foot), before a strict sizing, which then sizes for what is left. Raises
    DesignError.
    """
    if sizing not in SIZINGS:
        raise DesignError("sizing", f"must be one of {', '.join(SIZINGS)}, got {sizing!r}")
    values = {"leg_length": leg_length, "jump_rate": jump_rate, "mass_rate": mass_rate,
              "force_mass_rate": force_mass_rate}
    for name, value in values.items():
        if not math.isfinite(value):
            raise DesignError(name, f"must be a finite number, got {value!r}")
        if value < 0.0:
            raise DesignError(name, f"must not be negative, got {value!r}")
    check_constants(c)
    _check_positive_finite("leg_length", leg_length, LEG_LENGTH_RANGE)
    if (jump_rate > 0.0) == (force_mass_rate > 0.0):
        raise DesignError("jump_rate", "give exactly one of jump_rate (> 0) and "
                          "force_mass_rate (> 0)")
    m_max = float(max_mass_rate(c.k_act))
    if mass_rate > 0.0:
        _check_positive_finite("mass_rate", mass_rate, MASS_RATE_RANGE)
        if mass_rate >= m_max:
            raise DesignError("mass_rate", f"{mass_rate:g} gives rho_act <= 0: m_hat (m_hat+1) "
                              f"must be < k_act = {c.k_act:g}, i.e. m_hat < {m_max:.6g}")
    if jump_rate > 0.0:
        _check_positive_finite("jump_rate", jump_rate, JUMP_RATE_RANGE)
        objective = 0 if mass_rate > 0.0 else 1
        if objective == 1:
            mass_rate = _cached_optimum(1, jump_rate, c.k_act)
        if solve_foot:
            c = dataclasses.replace(c, k_foot=stiffest_foot(
                lambda k: design_for_jump_rate(jump_rate, mass_rate, leg_length, k), c))
        design = design_for_jump_rate(jump_rate, mass_rate, leg_length, c)
        if sizing == "strict":
            design = strictly_sized(
                lambda k: design_for_jump_rate(jump_rate, mass_rate, leg_length, c, k))
    else:
        _check_positive_finite("force_mass_rate", force_mass_rate, FORCE_MASS_RATE_RANGE)
        objective = 0 if mass_rate > 0.0 else 2
        if objective == 2:
            mass_rate = _cached_optimum(2, force_mass_rate, c.k_act)
        design = design_for_force_mass_rate(force_mass_rate, mass_rate, leg_length, c)
        if solve_foot and float(design.J_hat) > 0.0:
            c = dataclasses.replace(c, k_foot=stiffest_foot(
                lambda k: design_for_force_mass_rate(force_mass_rate, mass_rate, leg_length, k),
                c))
            design = design_for_force_mass_rate(force_mass_rate, mass_rate, leg_length, c)
        if not float(design.J_hat) > 0.0:
            raise DesignError("force_mass_rate", (
                f"F_hat = {force_mass_rate:g} cannot lift the body at m_hat = {mass_rate:.6g}: "
                f"needs F (m_hat+1) > m_hat M g (J would be {float(design.J_hat):.4g})"))
        if sizing == "strict":
            design = strictly_sized(lambda k: design_for_force_mass_rate(
                force_mass_rate, mass_rate, leg_length, c, k))
    check_feasible(design)
    return design, objective


@functools.lru_cache(maxsize=4096)
def _cached_optimum(objective: int, value: float, k_act: float) -> float:
    """The optimal m_hat of one scalar question; it depends on neither l nor M, so cache it."""
    search = optimal_mass_rate_min_force if objective == 1 else optimal_mass_rate_max_jump
    return float(search(value, k_act)[0])


def check_feasible(design: Design) -> None:
    """Raise DesignError unless a scalar design is physical: rho_act > 0, F(m+1) > m M g, finite."""
    if not float(design.rho_act) > 0.0:
        raise DesignError("mass_rate", f"rho_act = {float(design.rho_act):.4g} <= 0")
    m_hat, weight = float(design.m_hat), float(design.M) * design.constants.g
    if not float(design.F) * (m_hat + 1.0) > m_hat * weight:
        raise DesignError("jump_rate", "F (m_hat+1) <= m_hat M g: the actuator cannot lift the body")
    for name, value in design.scalar().items():
        if not math.isfinite(value):
            raise DesignError(name, f"the design is not finite ({name} = {value!r}); "
                              "the request is outside what floating point can represent")
