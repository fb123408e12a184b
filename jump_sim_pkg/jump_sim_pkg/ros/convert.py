"""Conversions between jump_msgs_defs messages and the pure sim core (no rclpy)."""

from __future__ import annotations

import array
import bisect
import math
import operator

from builtin_interfaces.msg import Time
from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import JumpResult, JumpState, JumpTrajectory, JumpVerdict, SimSettings

from jump_sim_pkg.core.outcome import CONTROL_NAMES, Control, JumpOutcome, Sample
from jump_sim_pkg.core.report import MEASURED_KEYS, settings_report, sim_report


# Fields of the Design message the robot is built from, and the RobotSpec field each fills.
_ROBOT_FIELDS = {"leg_length": "leg_length", "stroke": "stroke", "leg_diameter": "leg_diameter",
                 "body_mass": "body_mass", "leg_mass": "leg_mass", "force": "force",
                 "leg_axial_stiffness": "axial_stiffness"}


# Every figure a robot is built from lies within these, in SI units: far beyond any design
# the library answers (l from 1e-6 to 1e3 m), and far from where the simulation's products
# of them (M l / t^2, ...) overflow or underflow a float.
ROBOT_MAGNITUDES = (1e-60, 1e60)


def _check_magnitudes(message, prefix: str) -> None:
    """Every float of a message finite and within ROBOT_MAGNITUDES' largest: the sim and its
    report compute with them (a margin P_buc / load of a 1e308 P_buc is inf); ValueError names
    the first field that is not."""
    for name, kind in message.get_fields_and_field_types().items():
        if kind != "double":
            continue
        value = float(getattr(message, name))
        if not (math.isfinite(value) and abs(value) <= ROBOT_MAGNITUDES[1]):
            raise ValueError(f"{prefix}{name}: {value!r} is beyond what the simulation "
                             f"computes with (finite, at most {ROBOT_MAGNITUDES[1]:g} in SI "
                             "units)")


def robot_from_design(design: DesignMsg):
    """The physical RobotSpec of a Design message; ValueError names the first bad field."""
    from jump_sim_pkg.core.robot import RobotSpec  # MuJoCo: only the sim node builds robots
    _check_magnitudes(design, "design.")
    _check_magnitudes(design.constants, "design.constants.")
    if design.has_motor:
        _check_magnitudes(design.motor_drive, "design.motor_drive.")
    values = {}
    for field, spec_field in _ROBOT_FIELDS.items():
        value = float(getattr(design, field))
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"design.{field}: must be a finite number > 0, got {value!r}")
        if not ROBOT_MAGNITUDES[0] <= value <= ROBOT_MAGNITUDES[1]:
            raise ValueError(f"design.{field}: {value!r} is beyond what the simulation "
                             f"computes with ({ROBOT_MAGNITUDES[0]:g} to "
                             f"{ROBOT_MAGNITUDES[1]:g} in SI units)")
        values[spec_field] = value
    g = float(design.constants.g)
    if not (math.isfinite(g) and g > 0.0):
        raise ValueError(f"design.constants.g: must be a finite number > 0, got {g!r}")
    foot = {"foot_stiffness": float(design.constants.k_foot),
            "foot_damping_ratio": float(design.constants.zeta_foot)}
    if foot["foot_damping_ratio"] == 0.0 and foot["foot_stiffness"] == 0.0:
        foot["foot_damping_ratio"] = 1.0  # both left at their message defaults: no foot
    robot = RobotSpec(gravity=g, **values, **foot)
    robot.check()  # names a foot field that is out of range
    if design.has_motor:
        robot = robot.driven_by(*motor_drive_of(design))
    return robot


def motor_drive_of(design: DesignMsg):
    """(the Motor, the ratio [rad/m]) a Design message's stroke is driven by; ValueError (a
    Refused) names the field: a ratio that is not a finite number > 0, or one at which the
    motor cannot lift the body."""
    from jump_design_pkg.convert import motor_from_msg
    from jump_design_pkg.drive import RATIO_RANGE
    from jump_design_pkg.errors import Refused
    from jump_design_pkg.motor import lifting_ratio
    motor = motor_from_msg(design.motor, "design.motor")
    ratio = float(design.motor_drive.ratio)
    if not (math.isfinite(ratio) and RATIO_RANGE[0] <= ratio <= RATIO_RANGE[1]):
        raise Refused("design.motor_drive.ratio", f"must be a finite number in "
                      f"[{RATIO_RANGE[0]:g}, {RATIO_RANGE[1]:g}] rad/m, got {ratio!r}")
    n_lift = float(lifting_ratio(motor, float(design.body_mass), float(design.constants.g)))
    if not ratio > n_lift:
        raise Refused("design.motor_drive.ratio", (
            f"at {ratio:.6g} rad/m the motor cannot lift the body (needs > {n_lift:.6g})"))
    return motor, ratio


# JumpState's float64 fields in message order; each is the Sample attribute of the same name.
# JumpState's float fields, each with its unit, in message order
STATE_UNITS = {"body_height": "m", "body_velocity": "m/s", "leg_height": "m",
               "leg_velocity": "m/s", "stroke": "m", "com_height": "m", "com_velocity": "m/s",
               "ground_force": "N", "leg_force": "N", "actuator_force": "N"}
STATE_FIELDS = tuple(STATE_UNITS)
state_values = operator.attrgetter(*STATE_FIELDS)  # a Sample's STATE_FIELDS as a tuple


NANOSECONDS = 1_000_000_000  # [ns/s]


def split_stamp(seconds: float) -> tuple[int, int]:
    """builtin_interfaces/Time fields (sec, nanosec) of a time in seconds, rounded to 1 ns."""
    return divmod(round(seconds * NANOSECONDS), NANOSECONDS)


def stamp(seconds: float) -> Time:
    """The builtin Time of a time in seconds (the sim clock's), rounded to 1 ns."""
    sec, nanosec = split_stamp(seconds)
    return Time(sec=sec, nanosec=nanosec)


_row_values = operator.attrgetter("time", "phase", *STATE_FIELDS)


def trajectory_row(sample: Sample) -> tuple:
    """A sample as one row of a JumpTrajectory: time, phase, then STATE_FIELDS."""
    return _row_values(sample)


def add_event_row(rows: list[tuple], sample: Sample) -> None:
    """A state off the sample grid into a run's rows (trajectory_row()s in time order): the
    run's first and last (phase events), or the landing's peak load's, where it belongs in
    time; at the time of a row already there, it takes that row's place (the state is the
    same; a phase event names the phase it begins)."""
    row = trajectory_row(sample)
    at = bisect.bisect_left(rows, row[0], key=operator.itemgetter(0))
    if at < len(rows) and rows[at][0] == row[0]:
        rows[at] = row
    else:
        rows.insert(at, row)


def trajectory_msg(rows: list[tuple], design_id: str, start: Time, end: Time,
                   sample_period: float) -> JumpTrajectory:
    """A run's JumpTrajectory from its trajectory_row()s, in time order; stamped at `end`."""
    msg = JumpTrajectory(design_id=design_id, start=start, sample_period=sample_period)
    msg.header.stamp = end
    columns = list(zip(*rows)) if rows else [()] * (2 + len(STATE_FIELDS))
    msg.time = array.array("d", columns[0])
    msg.phase = array.array("B", columns[1])
    for field, column in zip(STATE_FIELDS, columns[2:]):
        setattr(msg, field, array.array("d", column))
    return msg


def state_msg(sample: Sample, design_id: str, stamp, msg: JumpState | None = None) -> JumpState:
    """Fill (or create) a JumpState message from a sample; stamp is a builtin Time."""
    msg = msg if msg is not None else JumpState()
    msg.header.stamp = stamp
    msg.design_id = design_id
    msg.phase = int(sample.phase)
    for field, value in zip(STATE_FIELDS, state_values(sample)):
        setattr(msg, field, value)
    return msg


def state_to_dict(msg: JumpState) -> dict:
    """A JumpState as a JSON-ready dict: time [s] on the sim clock, design_id, phase, and its
    float fields (SI units)."""
    out = {"time": msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9,
           "design_id": msg.design_id, "phase": int(msg.phase)}
    out.update({field: getattr(msg, field) for field in STATE_FIELDS})
    return out


def result_msg(outcome: JumpOutcome, design: DesignMsg) -> JumpResult:
    """A JumpResult message from a run's outcome and the design it simulated."""
    report = sim_report(outcome, float(design.stroke), float(design.buckling_load))
    return result_msg_from_report(report, design, int(outcome.landing))


# SimSettings.lockstep of a report's settings' lockstep (under outside control)
_LOCKSTEP = {True: SimSettings.LOCKSTEP_ON, False: SimSettings.LOCKSTEP_OFF}


def result_msg_from_report(report: dict, design: DesignMsg, landing_mode: int = 0) -> JumpResult:
    """A JumpResult message from a run's JSON object (report.sim_report, or a sweep row's
    "sim", which for a refused design has only status, message and counts)."""
    s = report.get("settings", {})
    control = CONTROL_NAMES.get(s.get("control", ""), Control.CANNED)
    settings = SimSettings(force_scale=s.get("force_scale", 0.0),
                           timestep=s.get("timestep", 0.0),
                           flight_timestep=s.get("flight_timestep", 0.0),
                           landing_mode=landing_mode,
                           contact_stiffness=s.get("contact_stiffness", 0.0),
                           stop_stiffness=s.get("stop_stiffness", 0.0),
                           contact_damping_ratio=s.get("contact_damping_ratio", 0.0),
                           max_sim_time=s.get("max_sim_time", 0.0), control=int(control))
    if control == Control.EXTERNAL:
        settings.control_rate = float(s.get("control_rate", 0.0))
        settings.lockstep = _LOCKSTEP[bool(s.get("lockstep", False))]
        settings.command_timeout = float(s.get("command_timeout", 0.0))
    fields = {key: report[key] for key in MEASURED_KEYS if key in report}
    if fields["status"] < 0:  # a sweep's row that never ran (its Dask task failed)
        fields["status"] = JumpResult.STATUS_REJECTED  # and its message says why
    return JumpResult(design_id=design.design_id, design=design, settings=settings, **fields)


def verdict_msg(design_id: str, values: dict) -> JumpVerdict:
    """A JumpVerdict message from verdict.judge's dict (or any subset of its keys)."""
    verdict = JumpVerdict(design_id=design_id)
    for key, value in values.items():
        setattr(verdict, key, value)
    return verdict


def result_to_dict(result: JumpResult) -> dict:
    """The measured part of a JumpResult as a JSON-ready dict, SI units (sim_report's keys)."""
    out = {key: getattr(result, key) for key in MEASURED_KEYS}
    s = result.settings
    out["settings"] = settings_report(s.force_scale, s.timestep, s.flight_timestep,
                                      s.landing_mode, s.contact_stiffness, s.stop_stiffness,
                                      s.contact_damping_ratio, s.max_sim_time,
                                      s.control or Control.CANNED, s.control_rate,
                                      s.lockstep == SimSettings.LOCKSTEP_ON, s.command_timeout)
    return out
