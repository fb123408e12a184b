"""The check of a measured jump against its prediction, the one the monitor and a sweep both
make (judge_run): pure Python, no ROS."""

from __future__ import annotations

import dataclasses
import math

from jump_sim_pkg.core import consistency


@dataclasses.dataclass(frozen=True)
class Tolerances:
    """Largest |relative error| that still passes, per checked figure [-]."""

    h_max: float = 0.005
    jump_rate: float = 0.005
    v_liftoff: float = 0.005
    e_los: float = 0.005
    # The loads' peaks: the push on rigid ground rings its contact up to 10.8 % over the
    # quasi-static F + m_l g (m^ = 20, J^ = 0.05); the landings agree within 0.1 % on rigid
    # ground and 1.5 % on feet down to a thirtieth of the leg's stiffness (docs/model.md).
    stroke_load: float = 0.15
    landing_load: float = 0.02
    # A motor-driven jump's stroke (MOTOR_CHECKS). Its power peaks where a fast ratio puts half
    # the no-load speed: early, while the leg still rings on its contact, which the prediction's
    # rigid leg does not (+1.02 % at 2 m, 5 times the optimal ratio; test_motor_sim).
    stroke_time: float = 0.005
    v_stroke_end: float = 0.005
    actuator_force: float = 0.005
    actuator_power: float = 0.02


TOLERANCE_NAMES = tuple(f.name for f in dataclasses.fields(Tolerances))

# (name, predicted key in the design dict, measured key in the result dict)
CHECKS = [("h_max", "h_max", "h_max"), ("jump_rate", "J_hat", "jump_rate"),
          ("v_liftoff", "v_jum", "v_liftoff"), ("e_los", "e_los", "e_los"),
          ("stroke_load", "P_str", "peak_leg_load_stroke")]
# The landing's prediction by landing mode (a result's settings.landing_mode); none: no check.
LANDING_PREDICTIONS = {"brake": "P_land", "locked": "P_land_locked"}
LANDING_CHECK = ("landing_load", "peak_leg_load_landing")
# A motor-driven jump's too: (name, the motor's predicted key in the judged design, measured
# key); for a jump of the ideal actuator their predicted, measured and error fields are 0.
MOTOR_CHECKS = [("stroke_time", "motor_t_acc", "stroke_time"),
                ("v_stroke_end", "motor_v_acc", "v_stroke_end"),
                ("actuator_force", "motor_force_peak", "peak_actuator_force"),
                ("actuator_power", "motor_power_max", "peak_actuator_power")]


def _motor_checks(design: dict, tolerances: Tolerances, verdict: dict) -> list:
    """MOTOR_CHECKS for a motor-driven design; for the ideal actuator's, none, and the
    verdict's fields for them 0."""
    if "motor" in design:
        return MOTOR_CHECKS
    for name, _, _ in MOTOR_CHECKS:
        _unchecked(name, tolerances, verdict)
    return []


# Said of a run an outside controller drove: what it is judged on.
OUTSIDE_CONTROL = ("outside control: no prediction to meet (the design's is of the sim's own "
                   "push, catch and brake), judged on its loads alone")


def _unchecked(name: str, tolerances: Tolerances, verdict: dict) -> None:
    """A check that does not apply: its fields 0 (its tolerance as set)."""
    verdict.update({f"predicted_{name}": 0.0, f"measured_{name}": 0.0,
                    f"{name}_rel_error": 0.0, f"{name}_tolerance": getattr(tolerances, name)})


def _checks(design: dict, result: dict, tolerances: Tolerances, verdict: dict) -> list:
    """The checks this run is judged by: CHECKS, MOTOR_CHECKS for a motor, the landing's for
    its landing mode; none for a run an outside controller drove. The verdict's fields of the
    checks left out are 0."""
    settings = result.get("settings", {})
    checks = list(CHECKS) + _motor_checks(design, tolerances, verdict)
    landing = settings.get("landing_mode", "none")
    if landing in LANDING_PREDICTIONS:
        checks.append((LANDING_CHECK[0], LANDING_PREDICTIONS[landing], LANDING_CHECK[1]))
    else:  # no landing simulated: nothing to check, and the fields say so with zeros
        _unchecked(LANDING_CHECK[0], tolerances, verdict)
    if settings.get("control", "canned") == "external":
        for name, _, _ in checks:
            _unchecked(name, tolerances, verdict)
        return []
    return checks


def relative_error(measured: float, predicted: float) -> float:
    """(measured - predicted) / predicted; inf where the prediction is 0 or not finite."""
    if predicted == 0.0 or not math.isfinite(predicted) or not math.isfinite(measured):
        return math.inf
    return (measured - predicted) / predicted


def judge_run(design: dict, result: dict, tolerances: Tolerances,
              simulated: bool = True) -> dict:
    """A run judged as the monitor and a sweep judge it: against the library's prediction for
    the robot that was simulated (consistency.check), never the figures the design carries;
    a design that contradicts itself fails by name. A run refused before it was simulated
    (simulated=False) is judged against its design as it came."""
    judged, contradiction = consistency.check(design) if simulated else (design, "")
    verdict = judge(judged, result, tolerances)
    if contradiction:
        verdict["passed"] = False
        verdict["reason"] = f"FAIL: {contradiction}; {verdict['reason']}"
    return verdict


def judge(design: dict, result: dict, tolerances: Tolerances) -> dict:
    """Compare a result (sim status and measured figures) with its design's prediction.

    Returns the verdict as a dict with the JumpVerdict field names. A jump that did not run to
    the end fails with the sim's reason. Whether the leg holds is a separate finding
    (leg_load_ok, and leg_fails() says where); the reason says both, the worse first: a leg
    that buckles leads ("LEG FAILS ...") even when the physics agreed with the prediction.
    """
    verdict: dict = {"passed": True, "missing": False, "motor": "motor" in design}
    failures, figures, failed = [], [], set()
    checks = _checks(design, result, tolerances, verdict)
    if not checks:  # a controller outside drove it: the prediction is of the sim's own push
        figures.append(f"{OUTSIDE_CONTROL} (measured h_max {float(result['h_max']):.6g} m, "
                       f"jump rate {float(result['jump_rate']):.6g})")
    for name, predicted_key, measured_key in checks:
        predicted, measured = float(design[predicted_key]), float(result[measured_key])
        error = relative_error(measured, predicted)
        tolerance = getattr(tolerances, name)
        verdict.update({f"predicted_{name}": predicted, f"measured_{name}": measured,
                        f"{name}_rel_error": error, f"{name}_tolerance": tolerance})
        text = f"{name} {measured:.6g} vs {predicted:.6g} ({100.0 * error:+.3f} %)"
        figures.append(text)
        if not abs(error) <= tolerance:
            failures.append(f"{text} beyond +-{100.0 * tolerance:g} %")
            failed.add(name)
    p_buc = float(design["P_buc"])
    loads = {"stroke": float(result["peak_leg_load_stroke"]),
             "landing": float(result["peak_leg_load_landing"])}
    verdict["buckling_load"] = p_buc
    for phase, load in loads.items():
        verdict[f"peak_leg_load_{phase}"] = load
        verdict[f"leg_load_margin_{phase}"] = p_buc / load if load > 0.0 else 0.0
    leg_ok = verdict["leg_load_ok"] = not leg_fails(verdict)
    legs = ", ".join(f"{phase} load {load:.4g} N = {load / p_buc:.3g} P_buc"
                     for phase, load in loads.items() if load > 0.0 and p_buc > 0.0)
    if result.get("status", 0) != 0:
        verdict["passed"] = False
        verdict["reason"] = f"FAIL: the simulation did not complete: {result.get('message', '')}"
    elif failures:
        verdict["passed"] = False
        verdict["reason"] = "FAIL: " + "; ".join(failures)
        if float(design.get("k_foot", 0.0)) > 0.0 and failed & FOOT_AFFECTS:
            verdict["reason"] += FOOT_NOTE
    else:
        verdict["reason"] = "PASS: " + "; ".join(figures)
    if legs and leg_ok:
        verdict["reason"] += f"; leg within P_buc = {p_buc:.4g} N ({legs})"
    elif legs:
        where = " and ".join(PHASE_WORDS[phase] for phase in leg_fails(verdict))
        verdict["reason"] = (f"LEG FAILS {where}: P_buc = {p_buc:.4g} N ({legs}); "
                             + verdict["reason"])
    return verdict


PHASE_WORDS = {"stroke": "during the push", "landing": "at landing"}
# Said with a failed prediction on a foot: the paper's h_max, and the landing load at its
# lift-off speed, do not count what a soft pad keeps of the push (docs/model.md, "a foot").
FOOT_NOTE = (" (on a foot: its pad keeps some of the push's energy, which (21) does not count;"
             " a soft foot lowers h_max and the landing load)")
FOOT_AFFECTS = {"h_max", "jump_rate", "v_liftoff", "landing_load"}  # the checks it moves


def leg_fails(verdict: dict) -> list[str]:
    """Where the measured leg load was not within P_buc (a NaN load is not): "stroke",
    "landing" (in that order); what leg_load_ok sums up."""
    return [phase for phase in PHASE_WORDS
            if not verdict.get(f"peak_leg_load_{phase}", 0.0) <= verdict.get("buckling_load", 0.0)]
