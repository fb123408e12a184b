"""The stack's wire contract: every topic, service and action name beside its QoS, in one
place that nodes and clients import (a node never imports another node for a name).

The stack's own names are relative: each node and client resolves them in its namespace, so
two stacks run side by side under two namespaces (`jumpctl up --namespace`, the launch file's
`namespace`). `/clock` and `/diagnostics` stay absolute, as ROS has them: one clock that
`use_sim_time` nodes follow, one diagnostics topic that an aggregator reads."""

from jump_stack_pkg.qos import (ACTION_REQUESTS, JOINT_STATES, KEPT_DESIGNS, KEPT_RESULTS,
                                 KEPT_TRAJECTORIES, KEPT_VERDICTS, LATCHED_DESIGN, MARKERS,
                                 PHASE_EVENTS, RELIABLE_EVENTS, SENSOR_STATE, STROKE_COMMANDS)

# The service (rclpy's default QoS for services) and the actions.
DESIGN_SERVICE = "jump/compute_design"  # jump_msgs_defs/srv/ComputeDesign
SIMULATE_ACTION = "jump/simulate"  # jump_msgs_defs/action/SimulateJump
SWEEP_ACTION = "jump/sweep"  # jump_msgs_defs/action/SimulateSweep
# The QoS of every action's goal, result and cancel services, for servers and clients alike:
# ActionServer(..., **ACTION_QOS), ActionClient(..., **ACTION_QOS).
ACTION_QOS = {f"{kind}_service_qos_profile": ACTION_REQUESTS
              for kind in ("goal", "result", "cancel")}

# Topics, each with the QoS its publishers use and its subscribers must match.
DESIGN_TOPIC, DESIGN_QOS = "jump/design", LATCHED_DESIGN  # msg/Design
SWEEP_DESIGN_QOS = KEPT_DESIGNS  # the sweep node's writer on DESIGN_TOPIC: every row's design
STATE_TOPIC, STATE_QOS = "jump/state", SENSOR_STATE  # msg/JumpState
PHASE_TOPIC, PHASE_QOS = "jump/phase", PHASE_EVENTS  # msg/JumpState at phase changes
RESULT_TOPIC, RESULT_QOS = "jump/result", KEPT_RESULTS  # msg/JumpResult
TRAJECTORY_TOPIC, TRAJECTORY_QOS = "jump/trajectory", KEPT_TRAJECTORIES  # msg/JumpTrajectory
VERDICT_TOPIC, VERDICT_QOS = "jump/verdict", KEPT_VERDICTS  # msg/JumpVerdict
JOINT_STATES_TOPIC, JOINT_STATES_QOS = "joint_states", JOINT_STATES  # sensor_msgs/JointState
CLOCK_TOPIC, CLOCK_QOS = "/clock", SENSOR_STATE  # rosgraph_msgs/Clock
DIAGNOSTICS_TOPIC, DIAGNOSTICS_QOS = "/diagnostics", RELIABLE_EVENTS  # diagnostic_msgs
# The robot of the run under way, as URDF (std_msgs/String), kept for a late subscriber as
# robot_state_publisher keeps its own; and drawn, leg and body (visualization_msgs/MarkerArray).
ROBOT_DESCRIPTION_TOPIC, ROBOT_DESCRIPTION_QOS = "robot_description", LATCHED_DESIGN
MARKERS_TOPIC, MARKERS_QOS = "jump/markers", MARKERS
# An outside controller's stroke force [N], one value of std_msgs/Float64MultiArray, as
# ros2_control's effort_controllers/JointGroupEffortController named stroke_effort_controller
# takes its commands (SimSettings.CONTROL_EXTERNAL).
STROKE_COMMANDS_TOPIC = "stroke_effort_controller/commands"
STROKE_COMMANDS_QOS = STROKE_COMMANDS

# The ROS simulation standard's services (simulation_interfaces/srv, each by its snake_case
# name, as other simulators serve them) and its SimulateSteps action, served by the sim node
# (rclpy's default QoS for services).
SIMULATION_SERVICES = {name: name for name in (
    "get_simulator_features", "get_simulation_state", "set_simulation_state",
    "reset_simulation", "step_simulation", "spawn_entity", "delete_entity", "get_entities",
    "get_entity_state")}
SIMULATE_STEPS_ACTION = "simulate_steps"

# Design ids of a sweep's rows start with this: they are published on DESIGN_TOPIC with their
# results, and a sim node in auto mode does not jump them again.
SWEEP_ID_PREFIX = "sweep"

# The node names the stack starts, as `jumpctl up` and the launch file name them.
NODE_NAMES = ("design_node", "sim_node", "monitor_node", "sweep_node")

# Every parameter each node declares, with its type, so that a launcher can check what it is
# given before it starts anything (test_parameters.py pins this to the nodes themselves).
# Each node still checks ranges itself, at declaration.
NODE_PARAMETERS: dict[str, dict[str, type]] = {
    "design_node": {name: float for name in ("k_loa", "k_act", "n", "rho_fra", "e", "k_saf",
                                              "lacc_ratio", "g", "k_foot", "zeta_foot")},
    "sim_node": {"force_scale": float, "timestep": float, "flight_timestep": float,
                 "landing_mode": str, "sample_rate": float, "publish_rate": float,
                 "clock_rate": float, "joint_state_rate": float, "real_time_factor": float, "damping_ratio": float,
                 "max_sim_time": float, "auto_simulate": bool,
                 "robot_state_publisher": str, "control": str, "control_rate": float,
                 "lockstep": bool, "command_timeout": float, "controller": str},
    "monitor_node": {"h_max_tolerance": float, "jump_rate_tolerance": float,
                     "v_liftoff_tolerance": float, "e_los_tolerance": float,
                     "stroke_load_tolerance": float, "landing_load_tolerance": float,
                     "stroke_time_tolerance": float, "v_stroke_end_tolerance": float,
                     "actuator_force_tolerance": float, "actuator_power_tolerance": float,
                     "result_timeout": float, "expect_every_design": bool},
    "sweep_node": {"workers": int, "scheduler": str, "allowed_schedulers": str,
                   "max_workers": int},
    "reference_controller": {"robot_description": str, "start_time": float,
                             "control_rate": float},
}
# Every node has rclpy's own too.
COMMON_PARAMETERS: dict[str, type] = {"use_sim_time": bool,
                                      "start_type_description_service": bool}
