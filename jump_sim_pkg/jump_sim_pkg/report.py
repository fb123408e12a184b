"""A run's outcome as the JSON object jumpctl prints under "sim" (SI units): the one place the
derived figures (jump rate, leg-load margins) are computed, for the sim node's JumpResult and
for the sweep's rows alike. Pure Python, no ROS."""

from __future__ import annotations

import math

from jump_sim_pkg.outcome import JumpOutcome, Landing

LANDING_NAMES = {"none": Landing.NONE, "brake": Landing.BRAKE, "locked": Landing.LOCKED}
LANDING_LABELS = {int(mode): name for name, mode in LANDING_NAMES.items()}

# JumpResult's measured fields, in message order; each is the key of the same name in the report.
MEASURED_KEYS = ("status", "message", "h_max", "jump_rate", "v_liftoff", "v_stroke_end",
                 "e_los", "peak_leg_load_stroke", "peak_leg_load_landing",
                 "leg_load_margin_stroke", "leg_load_margin_landing", "t_stroke_start",
                 "t_catch", "t_liftoff", "t_apex", "t_touchdown", "t_settled", "steps",
                 "flight_steps", "sim_time", "wall_time", "mujoco_version")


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
    out["settings"] = {"force_scale": outcome.force_scale, "timestep": outcome.timestep,
                       "flight_timestep": outcome.flight_timestep,
                       "landing_mode": LANDING_LABELS.get(int(outcome.landing),
                                                          str(int(outcome.landing))),
                       "contact_stiffness": outcome.contact_stiffness,
                       "stop_stiffness": outcome.stop_stiffness,
                       "contact_damping_ratio": outcome.damping_ratio,
                       "max_sim_time": outcome.max_sim_time}
    return out
