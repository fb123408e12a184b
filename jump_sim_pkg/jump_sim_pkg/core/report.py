"""A run's outcome as the JSON object jumpctl prints under "sim" (SI units): the one place the
derived figures (jump rate, leg-load margins) are computed, for the sim node's JumpResult and
for the sweep's rows alike. Pure Python, no ROS."""

from __future__ import annotations

import math

from jump_sim_pkg.core.outcome import CONTROL_LABELS, LANDING_LABELS, Control, JumpOutcome

# JumpResult's measured fields, in message order; each is the key of the same name in the report.
MEASURED_KEYS = ("status", "message", "h_max", "jump_rate", "v_liftoff", "v_stroke_end",
                 "e_los", "peak_leg_load_stroke", "peak_leg_load_landing",
                 "leg_load_margin_stroke", "leg_load_margin_landing", "t_stroke_start",
                 "t_catch", "stroke_time", "peak_actuator_force", "peak_actuator_power",
                 "t_liftoff", "t_apex", "t_touchdown", "t_settled", "steps", "flight_steps",
                 "sim_time", "wall_time", "commands", "commands_clipped", "mujoco_version")


def load_margin(p_buc: float, load: float) -> float:
    """P_buc over a measured load (>= 1: the leg holds); 0 where there was no load."""
    return p_buc / load if load > 0.0 and math.isfinite(p_buc) else 0.0


def sim_report(outcome: JumpOutcome, stroke: float, p_buc: float) -> dict:
    """The measured figures of a run of a robot with this stroke [m] and buckling load [N]."""
    out = {key: getattr(outcome, key) for key in MEASURED_KEYS if hasattr(outcome, key)}
    out["status"] = int(outcome.status)
    out["jump_rate"] = outcome.h_max / stroke if stroke > 0.0 else 0.0
    out["leg_load_margin_stroke"] = load_margin(p_buc, outcome.peak_leg_load_stroke)
    out["leg_load_margin_landing"] = load_margin(p_buc, outcome.peak_leg_load_landing)
    out = {key: out[key] for key in MEASURED_KEYS}
    out["settings"] = settings_report(outcome.force_scale, outcome.timestep,
                                      outcome.flight_timestep, outcome.landing,
                                      outcome.contact_stiffness, outcome.stop_stiffness,
                                      outcome.damping_ratio, outcome.max_sim_time,
                                      outcome.control, outcome.control_rate, outcome.lockstep,
                                      outcome.command_timeout)
    return out


def settings_report(force_scale: float, timestep: float, flight_timestep: float, landing: int,
                    contact_stiffness: float, stop_stiffness: float,
                    contact_damping_ratio: float, max_sim_time: float,
                    control: int = Control.CANNED, control_rate: float = 0.0,
                    lockstep: bool = False, command_timeout: float = 0.0) -> dict:
    """The settings a run used, as a report's "settings" (SI units; the landing and the
    control by their names): one place for an outcome's (sim_report) and a JumpResult's
    (convert.result_to_dict)."""
    return {"force_scale": force_scale, "timestep": timestep,
            "flight_timestep": flight_timestep,
            "landing_mode": LANDING_LABELS.get(int(landing), str(int(landing))),
            "contact_stiffness": contact_stiffness, "stop_stiffness": stop_stiffness,
            "contact_damping_ratio": contact_damping_ratio, "max_sim_time": max_sim_time,
            "control": CONTROL_LABELS.get(int(control), str(int(control))),
            "control_rate": control_rate, "lockstep": bool(lockstep),
            "command_timeout": command_timeout}
