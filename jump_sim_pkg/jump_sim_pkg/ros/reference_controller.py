"""A jump controller in a node of its own: the example to copy for driving the sim's robot, or
a real one, from outside.

It does what the sim does under its own control, from /joint_states alone: push at full force
until the stroke reaches its end stop, let go until the foot leaves the ground, hold the
stroke extended in flight, and on touchdown brake the body by velocity feedback while holding
its weight. Each state it hears is answered with one command on
stroke_effort_controller/commands (std_msgs/Float64MultiArray, one value: the stroke force
[N]), the convention of ros2_control's effort_controllers/JointGroupEffortController: so the
sim in lockstep advances one control period per answer.

What it knows of the robot comes from its URDF, which the sim sets as this node's
robot_description parameter before each run (sim_node's `controller` parameter, jumpctl jump
--controller): the stroke joint's effort limit (the actuator's force F) and upper limit (the
stroke's end stop), and the body link's mass. A new URDF starts a new jump; before it come the
sim's control_rate, for the landing brake's gain, and start_time, the run's start on the sim
clock, before which a state is another run's (still queued here: the sim's own runs publish
/joint_states too); after the run, start_time +inf: it answers nothing until the next.

Run it beside a stack: `python3 -m jump_sim_pkg.ros.reference_controller` (on a ROS install,
`ros2 run jump_sim_pkg reference_controller`), then `jumpctl jump ... --control external
--controller reference_controller`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree
from typing import Optional

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from jump_design_pkg.model import STANDARD_GRAVITY
from jump_stack_pkg.runtime import run_node
from jump_stack_pkg.wire import (JOINT_STATES_QOS, JOINT_STATES_TOPIC, STROKE_COMMANDS_QOS,
                                  STROKE_COMMANDS_TOPIC)
from jump_sim_pkg.ros.control_link import JOINT_NAMES

LEG_JOINT, STROKE_JOINT = JOINT_NAMES  # the robot's joints, in the URDF and /joint_states
BODY_LINK = "body"  # the URDF's link of the body
# [m/s^2] the body's weight is held at standard gravity: a URDF carries no g (a design of
# another g settles a little lower or higher on its brake)
G = STANDARD_GRAVITY
# The landing brake's gain, as a share of the body's mass per control period: each period the
# body's speed along the stroke falls by this share (discrete velocity feedback over a held
# command is stable below 2, and rings above 1).
BRAKE_SHARE = 0.5  # [-]


class Robot:
    """What the controller needs of the robot, read from its URDF: the actuator's force F
    [N] (the stroke's effort limit), the stroke's end [m] (its upper limit), the body's mass
    [kg]. ValueError names what the URDF lacks."""

    def __init__(self, urdf: str) -> None:
        try:
            root = ElementTree.fromstring(urdf)
        except ElementTree.ParseError as error:
            raise ValueError(f"robot_description: not XML: {error}") from None
        limit = root.find(f"joint[@name='{STROKE_JOINT}']/limit")
        mass = root.find(f"link[@name='{BODY_LINK}']/inertial/mass")
        if limit is None or mass is None:
            raise ValueError(f"robot_description: no joint {STROKE_JOINT!r} with a <limit>, "
                             f"or no link {BODY_LINK!r} with an inertial mass")
        self.force = float(limit.get("effort", "nan"))
        self.stroke_end = float(limit.get("upper", "nan"))
        self.body_mass = float(mass.get("value", "nan"))
        if not all(math.isfinite(v) and v > 0.0
                   for v in (self.force, self.stroke_end, self.body_mass)):
            raise ValueError("robot_description: the stroke's effort and upper limit and the "
                             "body's mass must be positive numbers")


class JumpReflex:
    """One jump's control law, state by state: push, let go, hold, brake. No ROS.

    period: the control period it brakes for [s]. It is a setting, not measured from the
    states' stamps: those run on the sim clock, which goes on from run to run, and a period
    measured from them differs in its last digits from run to run, and the run with it."""

    def __init__(self, robot: Robot, period: float) -> None:
        self.robot = robot
        self.period = period
        self.phase = "push"

    def command(self, stroke: float, stroke_speed: float, ground_force: float) -> float:
        """The stroke force [N] for the period that starts with this state: the stroke [m]
        and its speed [m/s], the ground's force on the foot [N]."""
        robot = self.robot
        if self.phase == "push":
            if stroke < robot.stroke_end:
                return robot.force
            self.phase = "let go"  # the end stop caught the body: the leg comes up
        if self.phase == "let go":
            if ground_force > 0.0:
                return 0.0
            self.phase = "flight"
        if self.phase == "flight":
            if ground_force <= 0.0:
                return robot.force  # the stroke held extended against its end stop
            self.phase = "brake"
        # Touchdown: hold the body's weight, and take the stroke's speed out of it.
        gain = BRAKE_SHARE * robot.body_mass / self.period
        force = robot.body_mass * G - gain * stroke_speed
        return min(max(force, -robot.force), robot.force)


class ReferenceController(Node):
    """The control law (JumpReflex) between /joint_states and the stroke's commands."""

    def __init__(self) -> None:
        super().__init__("reference_controller")
        self.declare_parameter("robot_description", "", ParameterDescriptor(
            description="the robot's URDF; set by the sim before each run, it starts a jump"))
        self.declare_parameter("start_time", 0.0, ParameterDescriptor(
            description="the run's start on the sim clock [s], set by the sim with the URDF: "
                        "states stamped before it are another run's, left unanswered"))
        self.declare_parameter("control_rate", 1000.0, ParameterDescriptor(
            description="the sim's control_rate, control periods per second of sim time "
                        "[Hz]: the landing brake's gain is set for that period",
            floating_point_range=[FloatingPointRange(from_value=1e-3, to_value=1e6)]))
        self.reflex: Optional[JumpReflex] = None
        self.answered = -math.inf  # [s] stamp of the last state answered
        self.add_on_set_parameters_callback(self._on_parameters)
        self._commands = self.create_publisher(Float64MultiArray, STROKE_COMMANDS_TOPIC,
                                               STROKE_COMMANDS_QOS)
        self.create_subscription(JointState, JOINT_STATES_TOPIC, self._on_state,
                                 JOINT_STATES_QOS)
        self.get_logger().info(f"answering {self.resolve_topic_name(JOINT_STATES_TOPIC)} on "
                               f"{self._commands.topic_name}")

    def _on_parameters(self, params) -> SetParametersResult:
        for param in params:
            if param.name == "robot_description":
                try:
                    self.reflex = JumpReflex(Robot(param.value),
                                             1.0 / self.get_parameter("control_rate").value)
                except ValueError as error:
                    return SetParametersResult(successful=False, reason=str(error))
            elif param.name == "start_time":  # +inf between runs: nothing is answered
                self.answered = param.value
            elif param.name == "control_rate" and self.reflex is not None:
                self.reflex.period = 1.0 / param.value
        return SetParametersResult(successful=True)

    def _on_state(self, state: JointState) -> None:
        if self.reflex is None:
            self.get_logger().warning("a joint state before any robot_description: not "
                                      "answered", throttle_duration_sec=5.0)
            return
        stamp = state.header.stamp.sec + 1e-9 * state.header.stamp.nanosec
        if stamp <= self.answered:  # a state of a run before (still queued here), or again
            return
        self.answered = stamp
        joint = {name: i for i, name in enumerate(state.name)}
        stroke, leg = joint[STROKE_JOINT], joint[LEG_JOINT]
        force = self.reflex.command(state.position[stroke], state.velocity[stroke],
                                    state.effort[leg])
        self._commands.publish(Float64MultiArray(data=[force]))


def main(args=None) -> None:
    run_node(ReferenceController, args)


if __name__ == "__main__":
    main()
