"""The Jazzy main() of every node of the stack, in one place."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from typing import Callable, Optional

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node

try:
    from rclpy._rclpy_pybind11 import RCLError
except ImportError:  # pragma: no cover - other rclpy layouts
    RCLError = RuntimeError


# Set by jump_sim_pkg.stack.Stack for the nodes it starts: the launcher's pid. Such a node asks
# the kernel for SIGTERM when its parent dies (PR_SET_PDEATHSIG), so a launcher killed with
# SIGKILL leaves no orphans; if the parent is already gone, the node does not start.
# That SIGTERM alone is not enough: under load a node can stay blocked in rcl_wait with
# rclpy's signal thread never woken. So a watchdog thread also looks at the parent
# and, once it is gone, asks again with a SIGTERM of its own and then ends the process for good.
PARENT_PID_ENV = "JUMP_STACK_PARENT_PID"
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
ORPHAN_POLL_PERIOD = 0.25  # [s] how often the watchdog looks at the parent
ORPHAN_GRACE = 3.0  # [s] from the parent gone to a hard exit, for the clean shutdown to finish


def _die_with_launcher() -> None:
    parent = os.environ.get(PARENT_PID_ENV)
    if not parent or not sys.platform.startswith("linux"):
        return
    import ctypes
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    if str(os.getppid()) != parent:  # the launcher died before the request took hold
        sys.exit(1)
    threading.Thread(target=_orphan_watchdog, args=(int(parent),), daemon=True,
                     name="orphan-watchdog").start()


def _orphan_watchdog(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(ORPHAN_POLL_PERIOD)
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(ORPHAN_GRACE)
    os._exit(1)


def run_node(make_node: Callable[[], Node], args=None,
             make_executor: Optional[Callable[[], Executor]] = None,
             on_exit: Optional[Callable[[Node], None]] = None) -> None:
    """rclpy.init, build the node, spin until Ctrl-C / SIGTERM / shutdown, clean up.

    rclpy's signal handler shuts the context down; the executor may then fail to build its
    wait set (RCLError) instead of raising ExternalShutdownException: both mean "stop".
    """
    _die_with_launcher()
    rclpy.init(args=args)
    try:
        node = make_node()
    except (ParameterException, ValueError) as error:  # a value given at start-up refused
        print(f"{getattr(make_node, '__name__', 'node')}: refused: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    except RCLError:
        if rclpy.ok():
            raise
        return  # stopped (SIGINT, SIGTERM) while it was being built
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
