"""Whether a design's figures agree with each other: the monitor judges a jump against the
design library's own prediction for the robot that was simulated, never against numbers a
sender wrote into the design. Pure Python, no ROS, no MuJoCo."""

from __future__ import annotations

import math

from jump_design_pkg import model, quantities
# Largest relative difference between a design's figure and the library's for the same robot
# [-]: the library's own answers come back through float64 messages unchanged, so anything
# beyond rounding is a contradiction.
AGREEMENT = 1e-9  # [-]


def _constants(design: dict) -> model.Constants:
    return model.Constants(**{q.field: float(design[q.key]) for q in quantities.CONSTANTS})


def rederived(design: dict) -> tuple[dict, list[str]]:
    """(the library's design for this design's force, mass rate, leg length, constants and
    sizing; the message fields whose figures contradict it). With contradictions, the rederived
    figures may be NaN: the design is not one the library could have answered."""
    inputs = {"force": design.get("F"), "mass_rate": design.get("m_hat"),
              "leg_length": design.get("l"),
              **{f"constants.{q.field}": design.get(q.key) for q in quantities.CONSTANTS}}
    optional = {f"constants.{name}" for name in model.OPTIONAL_CONSTANTS}  # 0: none
    bad = [name for name, value in inputs.items()
           if not (isinstance(value, (int, float)) and math.isfinite(value)
                   and (value > 0.0 or (value == 0.0 and name in optional)))]
    if bad:
        return {}, bad
    sizing = design.get("sizing", "paper")
    if sizing not in model.SIZINGS:
        return {}, ["sizing"]
    try:
        constants = _constants(design)
        m_hat, l = float(design["m_hat"]), float(design["l"])
        # paper: eq. (13)'s leg; strict: the leg it carries, checked to be the strict one below
        d_scale = (1.0 if sizing == "paper"
                   else float(design["d"]) / float(model.leg_diameter(m_hat, l, constants)))
        robot = model.design_from_force(float(design["F"]), m_hat, l, constants, d_scale)
        fresh = robot.scalar()
    except (ArithmeticError, ValueError, KeyError) as error:
        return {}, [f"design ({type(error).__name__}: {error})"]
    fields = {q.key: q.field for q in quantities.DESIGN}
    wrong = []
    for key, value in fresh.items():
        given = float(design[key])
        if math.isnan(given) and math.isnan(value):  # no lift: no v_acc, h_max, ... for both
            continue
        if not (math.isfinite(given) and math.isfinite(value)
                and abs(given - value) <= AGREEMENT * max(abs(value), 1e-300)):
            wrong.append(fields[key])
    if sizing == "strict" and not wrong and not model.is_strictly_sized(robot):
        wrong.append("leg_diameter")  # self-consistent, but not the strict leg
    return {**design, **fresh}, wrong


def predicted_for_robot(design: dict) -> dict:
    """The predictions the verdict checks, from the physical robot the sim builds (the
    design's l, l_acc, d, m_b, m_l, F and constants), by eqs. (11) and (19)-(22)."""
    c = _constants(design)
    m_b, m_l, force = float(design["m_b"]), float(design["m_l"]), float(design["F"])
    l_acc, l = float(design["l_acc"]), float(design["l"])
    m_hat, m_total = m_b / m_l, m_b + m_l
    e_los = float(model.loss_coefficient(m_hat))
    v_jum = e_los * float(model.stroke_velocity(force, m_hat, m_total, l_acc, c.g))
    h_max = v_jum ** 2 / (2.0 * c.g)
    return {"h_max": h_max, "J_hat": h_max / l_acc, "v_jum": v_jum, "e_los": e_los,
            "P_buc": float(model.buckling_load(float(design["d"]), l, c))}


def check(design: dict) -> tuple[dict, str]:
    """(the design with the predictions for the robot that is simulated, and "" or the reason
    its figures contradict each other)."""
    fresh, wrong = rederived(design)
    if not wrong:
        return {**design, **predicted_for_robot(design)}, ""
    named = ", ".join(wrong[:5]) + (f" and {len(wrong) - 5} more" if len(wrong) > 5 else "")
    try:
        judged = {**design, **predicted_for_robot(design)}
    except (ArithmeticError, ValueError, KeyError):
        judged = design
    return judged, (f"the design contradicts itself: {named} disagree with the design "
                    "equations for its force, mass rate, leg length and constants")

