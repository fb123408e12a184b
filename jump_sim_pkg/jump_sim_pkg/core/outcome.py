"""What a jump run takes and gives: its configuration, phases, samples and outcome, and the
enums the messages carry. Pure Python: no MuJoCo import, so that the monitor and clients that
read results do not load it."""

from __future__ import annotations

import dataclasses
import enum
import importlib.metadata
import math
from typing import Optional

MUJOCO_VERSION = importlib.metadata.version("mujoco")  # of the MuJoCo that runs the jumps
# Slowest pacing a run accepts (0 aside): a thousandth of real time [-].
MIN_REAL_TIME_FACTOR = 1e-3  # [-]
# Smallest share of F a run's actuator may deliver, as the sim node's force_scale takes it [-].
MIN_FORCE_SCALE = 1e-6  # [-]


class Phase(enum.IntEnum):
    """Phases of a jump; values are JumpState.PHASE_*."""

    CROUCHED = 0
    STROKE = 1
    FLIGHT = 2
    LANDING = 3
    SETTLED = 4
    ENDED = 5  # stopped before settling: the outcome's status says why


class Status(enum.IntEnum):
    """Outcome of a run; values are JumpResult.STATUS_*."""

    OK = 0
    REJECTED = 1
    NO_JUMP = 2
    DIVERGED = 3
    CANCELLED = 4
    TIMEOUT = 5
    FAILED = 6  # the sim node could not run it (a fault of its own, not of the run)


class Landing(enum.IntEnum):
    """Landing models; values are SimSettings.LANDING_*."""

    NONE = 1  # stop at the apex
    BRAKE = 2  # the stroke is the shock absorber: body braked by the actuator at up to F
    LOCKED = 3  # the stroke is locked at touchdown: the whole robot strikes through the leg


# The one table of landing modes: each mode's name, as the sim node's landing_mode parameter,
# jumpctl's --landing and a report's settings say it; the name of a mode value.
LANDING_NAMES = {mode.name.lower(): mode for mode in Landing}
LANDING_LABELS = {int(mode): name for name, mode in LANDING_NAMES.items()}


class Control(enum.IntEnum):
    """Who drives the stroke; values are SimSettings.CONTROL_*."""

    CANNED = 1  # the sim itself: push, catch, hold in flight, brake the landing
    EXTERNAL = 2  # an outside controller's force commands, one a control period (control.py)


# The one table of control modes, as the sim node's `control` parameter, jumpctl's --control
# and a report's settings name them.
CONTROL_NAMES = {mode.name.lower(): mode for mode in Control}
CONTROL_LABELS = {int(mode): name for name, mode in CONTROL_NAMES.items()}


@dataclasses.dataclass(frozen=True)
class SimConfig:
    """How to simulate; SI units."""

    force_scale: float = 1.0  # actuator delivers force_scale * F [-]
    timestep: float = 0.0  # [s]; 0 = the policy above
    flight_timestep: float = 0.0  # RK4 step in free flight [s]; 0 = the policy above
    landing: Landing = Landing.BRAKE
    max_sim_time: float = 0.0  # [s]; 0 = policy (generous multiple of the robot's time scales)
    sample_period: float = 1e-3  # sim time between state samples [s]; 0 = phase changes only
    real_time_factor: float = 0.0  # 0 = as fast as possible, 1 = wall-clock real time
    damping_ratio: float = 1.0  # of end stops, and of a ground contact without a foot [-]; 1 = critical
    control: Control = Control.CANNED
    # Outside control (Control.EXTERNAL): a command is taken every 1/control_rate of sim time;
    # in lockstep the run waits for each one, up to command_timeout of wall time, and without
    # it the newest holds (a controller silent for command_timeout ends the run either way).
    control_rate: float = 1000.0  # [Hz] of sim time
    lockstep: bool = True
    command_timeout: float = 5.0  # [s] of wall time

    def check(self) -> None:
        """Raise ValueError naming the first field out of range."""
        checks = {
            # below, the actuator's force is lost beside the weights (and MuJoCo refuses a
            # control range that rounds to nothing)
            "force_scale": (self.force_scale, MIN_FORCE_SCALE, 1e3, False),
            "timestep": (self.timestep, 0.0, 1.0, False),
            "flight_timestep": (self.flight_timestep, 0.0, 1.0, False),
            "max_sim_time": (self.max_sim_time, 0.0, 1e5, False),
            "sample_period": (self.sample_period, 0.0, 1e3, False),
            "real_time_factor": (self.real_time_factor, 0.0, 1e3, False),
            "damping_ratio": (self.damping_ratio, 0.0, 100.0, True),
            "control_rate": (self.control_rate, 0.0, 1e6, True),
            "command_timeout": (self.command_timeout, 0.0, 3600.0, True),
        }
        for name, (value, low, high, strictly_positive) in checks.items():
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name}: must be a finite number, got {value!r}")
            if value < low or value > high or (strictly_positive and value <= 0.0):
                bound = "> 0" if strictly_positive else f">= {low:g}"
                raise ValueError(f"{name}: must be {bound} and <= {high:g}, got {value!r}")
        if 0.0 < self.real_time_factor < MIN_REAL_TIME_FACTOR:
            raise ValueError(f"real_time_factor: 0 (as fast as possible) or at least "
                             f"{MIN_REAL_TIME_FACTOR:g} (a 1 m jump then takes about 15 min), "
                             f"got {self.real_time_factor!r}")
        if not isinstance(self.landing, Landing):
            raise ValueError(f"landing: must be one of {[m.name for m in Landing]}")
        if not isinstance(self.control, Control):
            raise ValueError(f"control: must be one of {sorted(CONTROL_NAMES)}")
        if not isinstance(self.lockstep, bool):
            raise ValueError(f"lockstep: must be true or false, got {self.lockstep!r}")
        if self.control == Control.EXTERNAL and self.landing == Landing.LOCKED:
            raise ValueError("landing: locked is the sim's own landing (it locks the stroke in "
                             "the air); under control external the controller lands the "
                             "robot: landing brake (simulated) or none (stop at the apex)")


@dataclasses.dataclass(slots=True)
class Sample:
    """The robot's state at one instant, SI units; heights above the ground."""

    time: float  # sim time since the run started [s]
    phase: Phase
    body_height: float  # [m]
    body_velocity: float  # [m/s]
    leg_height: float  # foot (bottom of the column) [m]
    leg_velocity: float  # [m/s]
    stroke: float  # [m]
    stroke_velocity: float  # [m/s]
    com_height: float  # [m]
    com_velocity: float  # [m/s]
    ground_force: float  # [N]
    leg_force: float  # compressive axial force in the column [N]
    actuator_force: float  # [N]


@dataclasses.dataclass
class JumpOutcome:
    """What one run measured; SI units, times are sim time since the start [s]."""

    status: Status
    message: str
    h_max: float = 0.0  # apex of the CoM above its lift-off height [m]
    v_liftoff: float = 0.0  # CoM velocity at lift-off [m/s]
    v_stroke_end: float = 0.0  # body velocity when the end stop is reached [m/s]
    e_los: float = 0.0  # v_liftoff / v_stroke_end [-]
    peak_leg_load_stroke: float = 0.0  # [N]
    peak_leg_load_landing: float = 0.0  # [N]
    t_stroke_start: float = 0.0
    t_catch: float = 0.0
    stroke_time: float = 0.0  # t_catch - t_stroke_start [s]
    # the actuator's largest force and power F v along the stroke during the push, read
    # every step or every STROKE_READS-th of the stroke (phases.StrokeMeter) [N], [W]
    peak_actuator_force: float = 0.0
    peak_actuator_power: float = 0.0
    t_liftoff: float = 0.0
    t_apex: float = 0.0
    t_touchdown: float = 0.0
    t_settled: float = 0.0
    steps: int = 0  # all MuJoCo steps
    flight_steps: int = 0  # of which coarse RK4 steps in free flight
    steps_by_phase: dict = dataclasses.field(default_factory=dict)  # Phase name -> steps
    sim_time: float = 0.0  # sim time the run covered [s]
    wall_time: float = 0.0  # [s]
    timestep: float = 0.0  # Euler step on the ground and at impacts [s]
    flight_timestep: float = 0.0  # RK4 step in free flight [s]
    contact_stiffness: float = 0.0  # the leg in series with the foot [N/m]
    stop_stiffness: float = 0.0  # [N/m]
    damping_ratio: float = 0.0  # [-]
    force_scale: float = 0.0  # [-]
    landing: Landing = Landing.BRAKE
    max_sim_time: float = 0.0  # [s]
    control: Control = Control.CANNED
    control_rate: float = 0.0  # [Hz] of sim time; 0 under the sim's own control
    lockstep: bool = False
    command_timeout: float = 0.0  # [s] of wall time
    commands: int = 0  # outside control: commands applied, one a control period
    commands_clipped: int = 0  # of which beyond what the actuator gives, applied at its limit
    # the state at the landing's largest leg load (its leg_force is peak_leg_load_landing),
    # for a trajectory, whose samples on their grid miss the impact; None without a landing
    landing_peak: "Optional[Sample]" = None
    mujoco_version: str = MUJOCO_VERSION
