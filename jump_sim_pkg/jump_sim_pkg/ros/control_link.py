"""The sim node's side of outside control (SimSettings.CONTROL_EXTERNAL): the commands it
hears, checked and counted, into the run's CommandSlot (core/control.py); before a run's first
control period, the controller found and handed the run's robot; at the start of every
period, the state on /joint_states at once."""

from __future__ import annotations

import math
import time
from typing import Callable, Optional

from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from jump_stack_pkg.wire import (STROKE_COMMANDS_QOS,
                                  STROKE_COMMANDS_TOPIC)

from jump_sim_pkg.core.control import (WAIT_SLICE, CommandSlot, ControllerRefused,
                                       ControllerSilent, Stopped)
from jump_sim_pkg.core.outcome import Sample
from jump_sim_pkg.ros import convert

JOINT_NAMES = ("leg_z", "stroke")  # the MuJoCo joints, in /joint_states order
# A refused command's warning goes to the log at most this often [s].
REFUSAL_WARN_PERIOD = 5.0  # [s]


def joint_state(sample: Sample, stamp, msg: Optional[JointState] = None) -> JointState:
    """A state sample as JointState (filled in place if given): the foot's height and the
    stroke [m], their speeds [m/s], and their efforts [N]: the ground's force on the foot,
    the actuator's along the stroke."""
    msg = msg if msg is not None else JointState(name=list(JOINT_NAMES))
    msg.header.stamp = stamp
    msg.position = [sample.leg_height, sample.stroke]
    msg.velocity = [sample.leg_velocity, sample.stroke_velocity]
    msg.effort = [sample.ground_force, sample.actuator_force]
    return msg


class ControlLink:
    """Outside control through the sim node: its subscription to STROKE_COMMANDS_TOPIC, and
    a run's start and ticks. Commands heard between runs are checked and counted, never
    applied: each run takes a slot of its own."""

    def __init__(self, node: Node, joint_pub: Publisher) -> None:
        self._node = node
        self._joint_pub = joint_pub
        self._slot = CommandSlot()
        self.refused = 0  # commands refused since the node started
        self.last_refusal = ""  # why the last was
        self._clients: dict[str, object] = {}  # the controllers' set_parameters, by name
        self._sub = node.create_subscription(Float64MultiArray, STROKE_COMMANDS_TOPIC,
                                             self._on_command, STROKE_COMMANDS_QOS)
        self._msg = JointState(name=list(JOINT_NAMES))

    def _on_command(self, msg: Float64MultiArray) -> None:
        reason = self._slot.offer(msg.data)
        if reason:
            self.refused += 1
            self.last_refusal = reason
            self._node.get_logger().warning(
                f"a command on {self._sub.topic_name} not applied ({self.refused} so far): "
                f"{reason}; a run in lockstep waits for a good one, one without goes on with "
                f"the last good one", throttle_duration_sec=REFUSAL_WARN_PERIOD)

    def run(self, offset: float, urdf: str, controller: str, control_rate: float,
            timeout: float, should_stop: Optional[Callable[[], bool]]
            ) -> tuple[CommandSlot, Callable]:
        """A run under outside control: its command slot and its on_control, which at the
        first tick waits for the controller (and hands it the robot), and at every tick
        publishes the state stamped `offset` [s] on from its sim time."""
        slot = self._slot = CommandSlot()
        started = False

        def on_control(sample: Sample) -> None:
            nonlocal started
            if not started:
                # robot_description last: the others are in place when it starts a jump
                self._meet(controller, timeout, should_stop, control_rate=float(control_rate),
                           start_time=float(offset), robot_description=urdf)
                slot.forget()  # what came before the controller knew of this run
                started = True
            self._joint_pub.publish(joint_state(sample, convert.stamp(offset + sample.time),
                                                self._msg))
        return slot, on_control

    def end(self, controller: str) -> None:
        """A run under outside control is over: a named controller's start_time is set to
        +inf (not awaited), so that it answers none of the states until its next run (the
        sim's own runs publish /joint_states too, and an answer to one of them that reached
        the next run would be taken for that run's)."""
        if controller and controller in self._clients:
            self._clients[controller].call_async(SetParameters.Request(parameters=[
                Parameter("start_time", value=math.inf).to_parameter_msg()]))

    def _meet(self, controller: str, timeout: float,
              should_stop: Optional[Callable[[], bool]], **params) -> None:
        """Before the first tick: a controller that hears the state and sends commands (the
        named one, where one is), and the named one's parameters set and answered: its cue
        that a run starts. `params`, set in this order: control_rate [Hz] and start_time, the
        run's start on the sim clock [s] (the states stamped before are another run's), where
        it declares them; robot_description, the run's URDF, which it must take. ControllerSilent
        naming what is missing after `timeout` [s]; ControllerRefused naming what it refused."""
        deadline = time.monotonic() + timeout

        def wait(ready: Callable[[], bool], missing: str) -> None:
            while not ready():
                if should_stop is not None and should_stop():
                    raise Stopped()
                if time.monotonic() >= deadline:
                    raise ControllerSilent(f"{missing} within {timeout:g} s")
                time.sleep(WAIT_SLICE / 5.0)

        node, states = self._node, self._joint_pub.topic_name
        wait(lambda: self._heard_by(controller), (
            f"the controller {controller!r} not on {self._sub.topic_name} and {states}"
            if controller else f"no controller: nothing publishes on {self._sub.topic_name}"
            f" and subscribes to {states}"))
        if not controller:
            return
        client = self._client_of(controller)
        wait(client.service_is_ready, f"the controller {controller!r} not found (its "
                                      f"{client.srv_name} service)")
        future = client.call_async(SetParameters.Request(parameters=[
            Parameter(name, value=value).to_parameter_msg() for name, value in params.items()]))
        try:
            wait(future.done, f"the controller {controller!r} did not answer the run's "
                              f"parameters")
        finally:
            if not future.done():
                client.remove_pending_request(future)
        answer = future.result()
        if answer is None or len(answer.results) != len(params):
            raise ControllerSilent(f"the controller {controller!r} gave no answer to the "
                                   f"run's parameters")
        for name, result in zip(params, answer.results):
            # robot_description must be taken; the others only where they are declared
            if not result.successful and (name == "robot_description"
                                          or "declared" not in result.reason):
                raise ControllerRefused(f"controller: {controller!r} refused the run's {name}:"
                                        f" {result.reason}")
        node.get_logger().debug(f"controller {controller!r} has the run's robot")

    def _heard_by(self, controller: str) -> bool:
        """Whether the controller (any, where none is named) publishes the commands and
        subscribes to the states, as the graph shows: then its reader is found, and the first
        state goes to it."""
        node = self._node
        if not controller:
            return (self._sub.get_publisher_count() > 0
                    and self._joint_pub.get_subscription_count() > 0)
        full = (controller if controller.startswith("/")  # in this node's namespace
                else f"{node.get_namespace().rstrip('/')}/{controller}")

        def has(endpoints) -> bool:
            return any(f"{e.node_namespace.rstrip('/')}/{e.node_name}" == full
                       for e in endpoints)
        return (has(node.get_publishers_info_by_topic(self._sub.topic_name))
                and has(node.get_subscriptions_info_by_topic(self._joint_pub.topic_name)))

    def _client_of(self, controller: str):
        """The named controller's set_parameters client, kept for the controller of the last
        runs (one at a time: a goal may name any)."""
        if controller not in self._clients:
            for client in self._clients.values():
                self._node.destroy_client(client)
            self._clients = {controller: self._node.create_client(
                SetParameters, f"{controller}/set_parameters")}
        return self._clients[controller]
