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
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

try:
    from rclpy._rclpy_pybind11 import RCLError
except ImportError:  # pragma: no cover - other rclpy layouts
    RCLError = RuntimeError


# Set by jump_sim_pkg.ros.stack.Stack for the nodes it starts: the launcher's pid. Such a node asks
# the kernel for SIGTERM when its parent dies (PR_SET_PDEATHSIG), so a launcher killed with
# SIGKILL leaves no orphans; if the parent is already gone, the node does not start.
# That SIGTERM alone is not enough: under load a node can stay blocked in rcl_wait with its
# stop never acted on. So a watchdog thread also looks at the parent and, once it is gone,
# asks again with a SIGTERM of its own and then ends the process for good.
PARENT_PID_ENV = "JUMP_STACK_PARENT_PID"
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
ORPHAN_POLL_PERIOD = 0.25  # [s] how often the watchdog looks at the parent
ORPHAN_GRACE = 3.0  # [s] from the parent gone to a hard exit, for the clean shutdown to finish

# The signals that stop a node (exit 0, no traceback), whenever they come.
STOP_SIGNALS = frozenset({signal.SIGINT, signal.SIGTERM})


def hold_stop_signals() -> None:
    """Keep SIGINT and SIGTERM pending in this thread and every thread it starts from now on.

    A launcher calls this around starting a node so that the child execs with them held (the
    mask survives fork and exec): a signal in the child's first milliseconds, before Python
    has even imported the node's module, then waits for the node's StopSignals to take it.
    """
    signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)


def release_stop_signals() -> None:
    """Undo hold_stop_signals() in this thread."""
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


class StopSignals:
    """SIGINT and SIGTERM recorded as a stop, never raised into the code that runs.

    rclpy's handlers shut the context down at whatever moment the signal comes, and a node
    being built on a context shut down under it fails in rclpy's C code (an executor's guard
    condition: RCLError, then 'Exception ignored in Executor.__del__'). Here a stop is only
    recorded; the context is shut down only once the node is spinning (arm()), where a
    shutdown is what ends the spin. Before that, start-up runs to the next step and looks at
    `requested`. The signals are held in this thread and every thread it starts, and one
    thread of their own takes them (sigwait); a thread that was already running and does
    not hold them (an import's, numpy's BLAS threads) may take one instead, so a Python
    handler, which runs on the main thread, records it the same way.
    """

    def __init__(self) -> None:
        hold_stop_signals()
        self._lock = threading.RLock()  # the handler runs on the main thread, maybe in arm()
        self._armed = False
        self.requested = False
        for signum in STOP_SIGNALS:
            signal.signal(signum, lambda *_: self._stop())
        threading.Thread(target=self._wait, daemon=True, name="stop-signals").start()

    def _wait(self) -> None:
        while True:
            signal.sigwait(STOP_SIGNALS)
            self._stop()

    def _stop(self) -> None:
        with self._lock:
            self.requested = True
            if self._armed:
                rclpy.try_shutdown()

    def arm(self) -> bool:
        """From now on a stop shuts the context down; False if one came already."""
        with self._lock:
            self._armed = not self.requested
            return self._armed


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
    """rclpy.init, build the node, spin until SIGINT / SIGTERM / shutdown, clean up.

    A stop signal at any moment ends the process quietly (exit 0): before the node spins it
    is looked at between the steps of start-up (StopSignals), while it spins it shuts the
    context down, which ends the spin.
    """
    stop = StopSignals()
    _die_with_launcher()
    if stop.requested:
        return
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = executor = None
    try:
        if stop.requested:
            return
        try:
            node = make_node()
        except (ParameterException, ValueError) as error:  # a value given at start-up refused
            print(f"{getattr(make_node, '__name__', 'node')}: refused: {error}",
                  file=sys.stderr)
            rclpy.try_shutdown()
            sys.exit(2)
        if stop.requested:
            return
        # built before arm(): an executor built on a context a stop has shut down fails
        executor = make_executor() if make_executor is not None else SingleThreadedExecutor()
        executor.add_node(node)
        if not stop.arm():
            return
        try:
            executor.spin()
        except ExternalShutdownException:
            pass
        except RCLError:
            if rclpy.ok():
                raise
    finally:
        if node is not None and on_exit is not None:
            on_exit(node)
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            destroy_node(node)
        rclpy.try_shutdown()


def destroy_node(node: Node) -> None:
    """Destroy a node and everything it made, now, in this thread (its executor stopped).

    Node.destroy_node() leaves the node's waitables (action clients and servers) to the
    garbage collector, and its DDS endpoints alive with them. Collected later, in whatever
    thread the collection runs in (another client's executor, holding the GIL), their
    endpoints are deleted while Fast DDS may be delivering discovery data between the
    process's participants: a process with several clients deadlocked so, in the middle
    of taking an action result."""
    # imported here, not with this module: the import starts a native thread, which would not
    # hold the stop signals of a node started after it (StopSignals)
    from rclpy.action import ActionClient, ActionServer
    for waitable in list(node.waitables):
        if isinstance(waitable, (ActionClient, ActionServer)):  # the others go with the node
            waitable.destroy()
    node.destroy_node()
