"""Conversions between the pure design model and the jump_msgs_defs messages (no rclpy)."""

from __future__ import annotations


from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import DesignConstants

from jump_design_pkg import model

# Design message field -> model.Design attribute (which is also the JSON key).
DESIGN_FIELDS: dict[str, str] = {
    "jump_rate": "J_hat", "mass_rate": "m_hat", "force_mass_rate": "F_hat",
    "loss_coefficient": "e_los", "actuator_mass_ratio": "rho_act", "leg_length": "l",
    "stroke": "l_acc", "leg_diameter": "d", "body_mass": "m_b", "leg_mass": "m_l",
    "frame_mass": "m_fra", "actuator_mass": "m_act", "total_mass": "M", "force": "F",
    "design_load": "P", "buckling_load": "P_buc", "leg_axial_stiffness": "k_leg",
    "stroke_velocity": "v_acc", "jump_velocity": "v_jum", "predicted_h_max": "h_max",
    "stroke_time": "t_acc", "peak_power": "power_peak", "energy": "energy",
    "specific_power": "specific_power",
}

# DesignConstants field -> JSON key (E is upper case in the model's notation).
CONSTANT_KEYS: dict[str, str] = {"k_loa": "k_loa", "k_act": "k_act", "n": "n",
                                 "rho_fra": "rho_fra", "e": "E", "lacc_ratio": "lacc_ratio",
                                 "g": "g"}

# Units of the JSON keys, for tables.
UNITS: dict[str, str] = {
    "J_hat": "-", "m_hat": "-", "F_hat": "-", "e_los": "-", "rho_act": "-", "l": "m",
    "l_acc": "m", "d": "m", "m_b": "kg", "m_l": "kg", "m_fra": "kg", "m_act": "kg", "M": "kg",
    "F": "N", "P": "N", "P_buc": "N", "k_leg": "N/m", "v_acc": "m/s", "v_jum": "m/s",
    "h_max": "m", "t_acc": "s", "power_peak": "W", "energy": "J", "specific_power": "W/kg",
    **{key: model.CONSTANT_UNITS[field] for field, key in CONSTANT_KEYS.items()},
}


def constants_from_msg(msg: DesignConstants, defaults: model.Constants) -> model.Constants:
    """Model constants from a request message: a 0 field takes the default's value."""
    values = {}
    for field in CONSTANT_KEYS:
        value = float(getattr(msg, field))
        values[field] = getattr(defaults, field) if value == 0.0 else value
    return model.Constants(**values)


def fill_design_msg(msg: DesignMsg, design: model.Design, objective: int,
                    design_id: str) -> DesignMsg:
    """Fill a Design message (a response's own, say) from a scalar model design; returns msg."""
    msg.design_id = design_id
    msg.mass_rate_optimal = objective != 0
    msg.mass_rate_objective = objective
    for field in CONSTANT_KEYS:
        setattr(msg.constants, field, float(getattr(design.constants, field)))
    for field, attr in DESIGN_FIELDS.items():
        setattr(msg, field, float(getattr(design, attr)))
    return msg


def design_msg_to_dict(msg: DesignMsg) -> dict:
    """The design as one flat JSON-ready dict in SI units, keyed by the model's symbols."""
    out: dict = {"design_id": msg.design_id, "mass_rate_optimal": bool(msg.mass_rate_optimal),
                 "mass_rate_objective": int(msg.mass_rate_objective)}
    for field, key in DESIGN_FIELDS.items():
        out[key] = float(getattr(msg, field))
    for field, key in CONSTANT_KEYS.items():
        out[key] = float(getattr(msg.constants, field))
    return out
