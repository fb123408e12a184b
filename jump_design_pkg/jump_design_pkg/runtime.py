"""The Jazzy main() of every node of the stack, in one place."""

from __future__ import annotations

from typing import Callable, Optional

import rclpy
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node

try:
    from rclpy._rclpy_pybind11 import RCLError
except ImportError:  # pragma: no cover - other rclpy layouts
    RCLError = RuntimeError


def run_node(make_node: Callable[[], Node], args=None,
             make_executor: Optional[Callable[[], Executor]] = None,
             on_exit: Optional[Callable[[Node], None]] = None) -> None:
    """rclpy.init, build the node, spin until Ctrl-C / SIGTERM / shutdown, clean up.

    rclpy's signal handler shuts the context down; the executor may then fail to build its
    wait set (RCLError) instead of raising ExternalShutdownException: both mean "stop".
    """
    rclpy.init(args=args)
    node = make_node()
    executor = make_executor() if make_executor is not None else None
    try:
        if executor is None:
            rclpy.spin(node)
        else:
            executor.add_node(node)
            executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        if rclpy.ok():
            raise
    finally:
        if on_exit is not None:
            on_exit(node)
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
