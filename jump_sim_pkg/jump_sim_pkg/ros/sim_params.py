"""The sim node's parameters: each one's default, description and range, the checks rclpy's
ranges do not make, and a run's configuration from them and a goal's settings."""

from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidServiceNameException, InvalidTopicNameException
from rclpy.node import Node
from rclpy.validate_topic_name import validate_topic_name

from jump_stack_pkg.wire import (CLOCK_TOPIC, DESIGN_TOPIC, JOINT_STATES_TOPIC, MARKERS_TOPIC,
                                  ROBOT_DESCRIPTION_TOPIC, STATE_TOPIC, STROKE_COMMANDS_TOPIC,
                                  TRAJECTORY_TOPIC)
from jump_msgs_defs.msg import SimSettings

from jump_sim_pkg.core.outcome import (CONTROL_NAMES, LANDING_NAMES, MIN_FORCE_SCALE,
                                       MIN_REAL_TIME_FACTOR, Control, Landing, SimConfig)
from jump_sim_pkg.ros.live_streams import period_of


def _float(description: str, low: float, high: float) -> ParameterDescriptor:
    """A float parameter's descriptor: its description and the range rclpy enforces."""
    return ParameterDescriptor(description=description, floating_point_range=[
        FloatingPointRange(from_value=low, to_value=high)])


def _text(description: str, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(description=description, read_only=read_only)


# (name, default, descriptor), in the order `ros2 param list` shows them
PARAMETERS = [
    ("force_scale", 1.0, _float("the actuator delivers force_scale * F [-]", MIN_FORCE_SCALE,
                                1e3)),
    ("timestep", 0.0, _float("MuJoCo timestep (Euler) on the ground and at impacts [s]; 0 = "
                             "chosen from the robot's time scales", 0.0, 1.0)),
    ("flight_timestep", 0.0, _float("MuJoCo timestep (RK4) in free flight [s]; 0 = "
                                    "sqrt(l/g)/100, at most the sample period", 0.0, 1.0)),
    ("landing_mode", "brake", _text(
        "landing model: brake (stroke as shock absorber, braked at up to F), locked (stroke "
        "locked, the whole robot strikes), none (stop at the apex)")),
    ("sample_rate", 1000.0, _float(
        f"state samples a run takes in sim time [Hz], every one of them in its message on "
        f"{TRAJECTORY_TOPIC}; 0 = none (no trajectory, no live streams)", 0.0, 1e6)),
    ("publish_rate", 100.0, _float(
        f"live {STATE_TOPIC} and {JOINT_STATES_TOPIC} rate in sim time [Hz], at most "
        f"sample_rate; 0 = none (phase events only)", 0.0, 1e6)),
    ("clock_rate", 100.0, _float(f"{CLOCK_TOPIC} rate in sim time [Hz], at most sample_rate; "
                                 f"0 = with every state sample", 0.0, 1e6)),
    ("joint_state_rate", 0.0, _float(
        f"{JOINT_STATES_TOPIC} (and {MARKERS_TOPIC}) rate in sim time [Hz], at most "
        f"sample_rate; 0 = publish_rate; under outside control {JOINT_STATES_TOPIC} goes out "
        f"at control_rate", 0.0, 1e6)),
    ("real_time_factor", 0.0, _float(f"0 = as fast as possible, 1 = wall-clock real time, at "
                                     f"least {MIN_REAL_TIME_FACTOR:g} [-]", 0.0, 1e3)),
    ("damping_ratio", 1.0, _float(
        "damping ratio of the end stops, and of the ground contact without a foot (a foot's "
        "is the design's zeta_foot) [-]; 1 = critical", 1e-3, 100.0)),
    ("max_sim_time", 0.0, _float("sim time limit of one run [s]; 0 = from the robot's time "
                                 "scales", 0.0, 1e5)),
    ("robot_state_publisher", "", _text(
        f"a robot_state_publisher node, by its name in this node's namespace, that owns "
        f"{ROBOT_DESCRIPTION_TOPIC}: each run's URDF is set as its robot_description parameter "
        f"and this node publishes none; empty: this node publishes {ROBOT_DESCRIPTION_TOPIC} "
        f"itself", read_only=True)),
    ("auto_simulate", False, _text(f"simulate every design published on {DESIGN_TOPIC} (but a "
                                   f"sweep's rows, which the sweep node has jumped)")),
    ("control", "canned", _text(
        f"who drives the stroke: canned (the sim pushes, catches, holds and brakes by itself) "
        f"or external (the stroke force [N] from {STROKE_COMMANDS_TOPIC}, "
        f"std_msgs/Float64MultiArray, one value)")),
    ("control_rate", 1000.0, _float(
        f"under outside control, control periods per second of sim time [Hz]: at the start "
        f"of each, {JOINT_STATES_TOPIC} goes out and a command is taken", 1e-3, 1e6)),
    ("lockstep", True, _text(
        "under outside control, wait for the command that answers each period's state "
        "(deterministic); false: the newest command holds")),
    ("command_timeout", 5.0, _float(
        "under outside control, wall time a run waits for a command (lockstep), or runs "
        "without one, before it ends [s]", 1e-3, 3600.0)),
    ("controller", "", _text(
        "under outside control, a controller node, by its name in this node's namespace, "
        "whose robot_description parameter is set to each run's URDF, and awaited, before the "
        "run's first control period (its cue that a run starts); empty: none")),
]


def declare(node: Node) -> None:
    """Declare the sim node's parameters and check their start-up values, so that a bad
    launch file fails here rather than at the first run (rclpy checks only the declared
    ranges of those)."""
    for name, default, descriptor in PARAMETERS:
        node.declare_parameter(name, default, descriptor)
    checked = check([node.get_parameter(name) for name in
                     ("landing_mode", "real_time_factor", "control", "controller")])
    if not checked.successful:
        raise ValueError(checked.reason)
    node.add_on_set_parameters_callback(check)


def _controller_name_fault(name: str) -> str:
    """Why a controller node's name will not do ("" if it does)."""
    if not name:
        return ""
    try:
        validate_topic_name(f"{name}/set_parameters", is_service=True)
    except (InvalidTopicNameException, InvalidServiceNameException) as error:
        return f"not a node name ROS takes: {error}"
    return ""


def check(params) -> SetParametersResult:
    """The checks beyond the declared ranges, for start-up and every later change."""
    for param in params:
        value, fault = param.value, ""
        if param.name == "real_time_factor" and 0.0 < value < MIN_REAL_TIME_FACTOR:
            fault = f"0 or at least {MIN_REAL_TIME_FACTOR:g}, got {value!r}"
        elif param.name == "landing_mode" and value not in LANDING_NAMES:
            fault = f"must be one of {sorted(LANDING_NAMES)}, got {value!r}"
        elif param.name == "control" and value not in CONTROL_NAMES:
            fault = f"must be one of {sorted(CONTROL_NAMES)}, got {value!r}"
        elif param.name == "controller":
            fault = _controller_name_fault(value)
        if fault:
            return SetParametersResult(successful=False, reason=f"{param.name}: {fault}")
    return SetParametersResult(successful=True)


def _enum_of(value: int, default_value: int, parameter, names: dict, enum, field: str):
    """A goal's enum setting, or the node's parameter (by name) where it is DEFAULT."""
    if value == default_value:
        return names[parameter.value]
    if value in {int(member) for member in enum}:
        return enum(value)
    raise ValueError(f"settings.{field}: unknown value {value}")


def config_for(node: Node, settings: SimSettings) -> tuple[SimConfig, str]:
    """A run's configuration: goal settings where given (non-zero), else the node's
    parameters; and the controller to hand the run's robot to ("" none). ValueError names
    the setting that will not do."""
    def param(name: str):
        return node.get_parameter(name).value

    def pick(goal_value: float, name: str) -> float:
        return float(goal_value) if goal_value != 0.0 else param(name)

    landing = _enum_of(settings.landing_mode, SimSettings.LANDING_DEFAULT,
                       node.get_parameter("landing_mode"), LANDING_NAMES, Landing,
                       "landing_mode")
    control = _enum_of(settings.control, SimSettings.CONTROL_DEFAULT,
                       node.get_parameter("control"), CONTROL_NAMES, Control, "control")
    lockstep = {SimSettings.LOCKSTEP_DEFAULT: param("lockstep"), SimSettings.LOCKSTEP_ON: True,
                SimSettings.LOCKSTEP_OFF: False}.get(settings.lockstep)
    if lockstep is None:
        raise ValueError(f"settings.lockstep: unknown value {settings.lockstep}")
    controller = settings.controller or param("controller")
    fault = _controller_name_fault(controller)
    if fault:
        raise ValueError(f"settings.controller: {fault}")
    config = SimConfig(force_scale=pick(settings.force_scale, "force_scale"),
                       timestep=pick(settings.timestep, "timestep"),
                       flight_timestep=pick(settings.flight_timestep, "flight_timestep"),
                       landing=landing, max_sim_time=pick(settings.max_sim_time, "max_sim_time"),
                       sample_period=period_of(param("sample_rate")),
                       real_time_factor=param("real_time_factor"),
                       damping_ratio=param("damping_ratio"), control=control,
                       control_rate=pick(settings.control_rate, "control_rate"),
                       lockstep=lockstep,
                       command_timeout=pick(settings.command_timeout, "command_timeout"))
    return config, controller
