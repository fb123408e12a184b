"""The spawned robot's side of the sim node's simulation_interfaces (world_services.py): its
topics (its JointState out, its stroke commands in, in its namespace) and the standard's calls
about it: SpawnEntity, DeleteEntity, GetEntities, GetEntityState, ResetSimulation."""

from __future__ import annotations

from typing import Callable

from rclpy.exceptions import InvalidNamespaceException
from rclpy.node import Node
from rclpy.validate_namespace import validate_namespace
from sensor_msgs.msg import JointState
from simulation_interfaces.msg import Result
from simulation_interfaces.srv import SpawnEntity
from std_msgs.msg import Float64MultiArray, Header

from jump_stack_pkg.wire import (JOINT_STATES_QOS, JOINT_STATES_TOPIC, STROKE_COMMANDS_QOS,
                                  STROKE_COMMANDS_TOPIC)

from jump_sim_pkg.core.control import CommandSlot
from jump_sim_pkg.core.spawn import SpawnRefused
from jump_sim_pkg.core.world import World, WorldError
from jump_sim_pkg.ros import convert
from jump_sim_pkg.ros.control_link import JOINT_NAMES, REFUSAL_WARN_PERIOD


def result_of(code: str, message: str = "") -> Result:
    """The standard's Result of a code named as in Result.msg without its RESULT_, or as
    SpawnEntity's own codes (NAME_NOT_UNIQUE, ...)."""
    value = getattr(SpawnEntity.Response, code, None)
    if value is None:
        value = getattr(Result, f"RESULT_{code}")
    return Result(result=value, error_message=message)


class RobotTopics:
    """The spawned robot's topics: its JointState publisher and its command subscription, in
    its namespace; the commands checked (refusals counted, warned) and handed to the robot."""

    def __init__(self, node: Node, world: World) -> None:
        self._node, self._world = node, world
        self._topics = None  # (JointState publisher, command subscription) while one is spawned
        self._slot = CommandSlot()

    @property
    def refused(self) -> int:
        return self._slot.refused

    def names(self) -> tuple[str, str]:
        return self._topics[0].topic_name, self._topics[1].topic_name

    def make(self, namespace: str) -> None:
        prefix = f"{namespace}/" if namespace else ""
        self.drop()
        refused = self._slot.refused
        self._slot = CommandSlot()
        self._slot.refused = refused
        self._topics = (
            self._node.create_publisher(JointState, prefix + JOINT_STATES_TOPIC,
                                        JOINT_STATES_QOS),
            self._node.create_subscription(Float64MultiArray, prefix + STROKE_COMMANDS_TOPIC,
                                           self._on_command, STROKE_COMMANDS_QOS))

    def drop(self) -> None:
        if self._topics is not None:
            self._node.destroy_publisher(self._topics[0])
            self._node.destroy_subscription(self._topics[1])
            self._topics = None

    def _on_command(self, msg: Float64MultiArray) -> None:
        reason = self._slot.offer(msg.data)
        entity = self._world.entity
        if reason:
            self._node.get_logger().warning(
                f"a command on {self._topics[1].topic_name} not applied ({self._slot.refused} "
                f"so far): {reason}; the robot goes on with the last good one",
                throttle_duration_sec=REFUSAL_WARN_PERIOD)
        elif entity is not None:
            with self._world.lock:
                entity.offer(float(msg.data[0]))

    def publish(self, entity) -> None:
        """The robot's joint state now, stamped with the world's time."""
        if self._topics is None:
            return
        positions, velocities, efforts = entity.joints()
        self._topics[0].publish(JointState(
            header=Header(stamp=convert.stamp(self._world.time)), name=list(JOINT_NAMES),
            position=positions, velocity=velocities, effort=efforts))


def fill_entity_state(msg, state, time: float):
    """An EntityState message of a core LinkState at the world's time [s], in world."""
    msg.header = Header(stamp=convert.stamp(time), frame_id="world")
    p, o, twist, accel = msg.pose.position, msg.pose.orientation, msg.twist, msg.acceleration
    p.x, p.y, p.z = state.position
    o.w, o.x, o.y, o.z = state.orientation
    twist.linear.x, twist.linear.y, twist.linear.z = state.linear
    twist.angular.x, twist.angular.y, twist.angular.z = state.angular
    accel.linear.x, accel.linear.y, accel.linear.z = state.linear_acceleration
    accel.angular.x, accel.angular.y, accel.angular.z = state.angular_acceleration
    return msg


def checked_namespace(namespace: str) -> str:
    """A spawn's entity_namespace, without its trailing slash; NAMESPACE_INVALID if not one."""
    if not namespace:
        return ""
    try:
        validate_namespace(namespace if namespace.startswith("/") else "/" + namespace)
    except InvalidNamespaceException as error:
        raise SpawnRefused("NAMESPACE_INVALID", f"entity_namespace: {namespace!r}: "
                           f"{' '.join(str(error).split())}") from None
    return namespace.rstrip("/")


class EntityCalls:
    """The standard's calls about the robot: spawn, delete, list, state, reset. `busy()` says
    why the world may not be changed now ("" where it may). A refusal is raised (WorldError,
    SpawnRefused) and answered with its code by the service's wrapper (world_services.py)."""

    def __init__(self, node: Node, world: World, topics: RobotTopics,
                 busy: Callable[[], str]) -> None:
        self._node, self._world, self._topics, self._busy = node, world, topics, busy

    def _free(self) -> None:
        """WorldError INCORRECT_STATE where the world may not be changed now."""
        busy = self._busy()
        if busy:
            raise WorldError("INCORRECT_STATE", busy)

    def reset(self, request, response):
        self._free()
        with self._world.lock:
            self._world.reset(int(request.scope))
            if self._world.entity is None:
                self._topics.drop()
        response.result = result_of("OK")
        return response

    def spawn(self, request, response):
        self._free()
        pose = request.initial_pose
        p, o = pose.pose.position, pose.pose.orientation
        entity = self._world.spawn(
            request.name, request.allow_renaming, request.entity_resource.uri,
            request.entity_resource.resource_string,
            checked_namespace(request.entity_namespace), (p.x, p.y, p.z),
            (o.w, o.x, o.y, o.z), pose.header.frame_id)
        with self._world.lock:
            self._topics.make(entity.namespace)
            self._topics.publish(entity)
        response.entity_name = entity.name
        response.result = result_of("OK")
        self._node.get_logger().info(f"spawned {entity.name!r} ({entity.kind}); its states on "
                                     "%s, its commands on %s" % self._topics.names())
        return response

    def delete(self, request, response):
        self._free()
        with self._world.lock:
            self._world.delete(request.entity)
            self._topics.drop()
        response.result = result_of("OK")
        return response

    def entities(self, request, response):
        filters = request.filters
        unsupported = [name for name, given in (
            ("categories", filters.categories), ("tags", filters.tags.tags),
            ("bounds", filters.bounds.type != 0 or filters.bounds.points)) if given]
        if unsupported:
            raise WorldError("FEATURE_UNSUPPORTED", f"filters: {', '.join(unsupported)}: this "
                             "sim filters by name only")
        response.entities = self._world.names(filters.filter)
        response.result = result_of("OK")
        return response

    def entity_state(self, request, response):
        with self._world.lock:
            entity, link = self._world.find(request.entity)
            state = entity.link_state(link)
        fill_entity_state(response.state, state, self._world.time)
        response.result = result_of("OK")
        return response
