"""Each node's own status on /diagnostics every second, jump or no jump, as ROS's
diagnostic_updater publishes one: a DiagnosticStatus named "<node name>: <task>" (the name
under its namespace, if any), its hardware_id the node's fully qualified name, so that an
aggregator shows every node of the stack, and a node that stopped goes STALE there."""

from __future__ import annotations

from typing import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from jump_stack_pkg.wire import DIAGNOSTICS_QOS, DIAGNOSTICS_TOPIC

# diagnostic_updater's default period: an aggregator's default timeout for a status is 5 s.
STATUS_PERIOD = 1.0  # [s] of wall time

# What a node reports each period: (level, message, values), level a DiagnosticStatus level.
Report = Callable[[], tuple[int, str, dict]]


def status_publisher(node: Node):
    """The node's /diagnostics publisher (one a node, for its every status)."""
    return node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, DIAGNOSTICS_QOS)


def status_prefix(node: Node) -> str:
    """A status name's node part: its name, under its namespace if not the root (two stacks
    in two namespaces share /diagnostics): `monitor_node`, `left/monitor_node`."""
    return node.get_fully_qualified_name().lstrip("/")


def publish_status(node: Node, publisher, task: str, report: Report) -> None:
    """Publish the node's `task` status now, from report()."""
    level, message, values = report()
    status = DiagnosticStatus(level=level, name=f"{status_prefix(node)}: {task}", message=message,
                              hardware_id=node.get_fully_qualified_name(),
                              values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    array = DiagnosticArray(status=[status])
    array.header.stamp = node.get_clock().now().to_msg()
    publisher.publish(array)


def report_every_second(node: Node, task: str, report: Report, publisher=None):
    """Publish the node's `task` status every STATUS_PERIOD of wall time, with use_sim_time
    too (/clock ticks only while a jump runs); returns the publisher."""
    publisher = publisher if publisher is not None else status_publisher(node)
    node.create_timer(STATUS_PERIOD, lambda: publish_status(node, publisher, task, report),
                      clock=Clock(clock_type=ClockType.STEADY_TIME))
    return publisher


OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
