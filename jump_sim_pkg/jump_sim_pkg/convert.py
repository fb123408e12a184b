"""Conversions between jump_msgs_defs messages and the pure sim core (no rclpy)."""

from __future__ import annotations

import math
import operator

from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, JumpState, SimSettings

from jump_sim_pkg.jump import JumpOutcome, Landing, Sample
from jump_sim_pkg.robot import RobotSpec

LANDING_NAMES = {"none": Landing.NONE, "brake": Landing.BRAKE, "locked": Landing.LOCKED}
LANDING_LABELS = {int(mode): name for name, mode in LANDING_NAMES.items()}

# Fields of the Design message the robot is built from, and the RobotSpec field each fills.
_ROBOT_FIELDS = {"leg_length": "leg_length", "stroke": "stroke", "leg_diameter": "leg_diameter",
                 "body_mass": "body_mass", "leg_mass": "leg_mass", "force": "force",
                 "leg_axial_stiffness": "axial_stiffness"}


def robot_from_design(design: DesignMsg) -> RobotSpec:
    """The physical robot of a Design message; ValueError names the first bad field."""
    values = {}
    for field, spec_field in _ROBOT_FIELDS.items():
        value = float(getattr(design, field))
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"design.{field}: must be a finite number > 0, got {value!r}")
        values[spec_field] = value
    g = float(design.constants.g)
    if not (math.isfinite(g) and g > 0.0):
        raise ValueError(f"design.constants.g: must be a finite number > 0, got {g!r}")
    return RobotSpec(gravity=g, **values)


# JumpState's float64 fields in message order; each is the Sample attribute of the same name.
STATE_FIELDS = ("body_height", "body_velocity", "leg_height", "leg_velocity", "stroke",
                "com_height", "com_velocity", "ground_force", "leg_force", "actuator_force")
state_values = operator.attrgetter(*STATE_FIELDS)  # a Sample's STATE_FIELDS as a tuple


def state_msg(sample: Sample, design_id: str, stamp, msg: JumpState | None = None) -> JumpState:
    """Fill (or create) a JumpState message from a sample; stamp is a builtin Time."""
    msg = msg if msg is not None else JumpState()
    msg.header.stamp = stamp
    msg.design_id = design_id
    msg.phase = int(sample.phase)
    for field, value in zip(STATE_FIELDS, state_values(sample)):
        setattr(msg, field, value)
    return msg


def result_msg(outcome: JumpOutcome, design: DesignMsg) -> JumpResult:
    """A JumpResult message from a run's outcome and the design it simulated."""
    p_buc = float(design.buckling_load)

    def margin(load: float) -> float:
        return p_buc / load if load > 0.0 and math.isfinite(p_buc) else 0.0

    settings = SimSettings(force_scale=outcome.force_scale, timestep=outcome.timestep,
                           flight_timestep=outcome.flight_timestep,
                           landing_mode=int(outcome.landing),
                           contact_stiffness=outcome.contact_stiffness,
                           stop_stiffness=outcome.stop_stiffness,
                           contact_damping_ratio=outcome.damping_ratio,
                           max_sim_time=outcome.max_sim_time)
    stroke = float(design.stroke)
    return JumpResult(
        design_id=design.design_id, status=int(outcome.status), message=outcome.message,
        design=design, settings=settings, h_max=outcome.h_max,
        jump_rate=outcome.h_max / stroke if stroke > 0.0 else 0.0,
        v_liftoff=outcome.v_liftoff, v_stroke_end=outcome.v_stroke_end, e_los=outcome.e_los,
        peak_leg_load_stroke=outcome.peak_leg_load_stroke,
        peak_leg_load_landing=outcome.peak_leg_load_landing,
        leg_load_margin_stroke=margin(outcome.peak_leg_load_stroke),
        leg_load_margin_landing=margin(outcome.peak_leg_load_landing),
        t_stroke_start=outcome.t_stroke_start, t_catch=outcome.t_catch,
        t_liftoff=outcome.t_liftoff, t_apex=outcome.t_apex, t_touchdown=outcome.t_touchdown,
        t_settled=outcome.t_settled, steps=outcome.steps, flight_steps=outcome.flight_steps,
        sim_time=outcome.sim_time, wall_time=outcome.wall_time,
        mujoco_version=outcome.mujoco_version)


def result_to_dict(result: JumpResult) -> dict:
    """The measured part of a JumpResult as a JSON-ready dict, SI units."""
    keys = ["status", "message", "h_max", "jump_rate", "v_liftoff", "v_stroke_end", "e_los",
            "peak_leg_load_stroke", "peak_leg_load_landing", "leg_load_margin_stroke",
            "leg_load_margin_landing", "t_stroke_start", "t_catch", "t_liftoff", "t_apex",
            "t_touchdown", "t_settled", "steps", "flight_steps", "sim_time", "wall_time",
            "mujoco_version"]
    out = {key: getattr(result, key) for key in keys}
    s = result.settings
    out["settings"] = {"force_scale": s.force_scale, "timestep": s.timestep,
                       "flight_timestep": s.flight_timestep,
                       "landing_mode": LANDING_LABELS.get(s.landing_mode,
                                                          str(s.landing_mode)),
                       "contact_stiffness": s.contact_stiffness,
                       "stop_stiffness": s.stop_stiffness,
                       "contact_damping_ratio": s.contact_damping_ratio,
                       "max_sim_time": s.max_sim_time}
    return out
