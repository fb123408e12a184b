"""The channel from an outside controller to a run (SimConfig.control EXTERNAL): its stroke
force commands as they arrive, from any thread, checked before any is applied; and the wait
of a run in lockstep for the command that answers its state. Pure Python, no ROS, no MuJoCo:
the sim node's subscription offers what it hears (ros/control_link.py), a test's thread may
offer as well."""

from __future__ import annotations

import math
import threading
import time
from typing import Callable, Optional, Sequence

# A run in lockstep waits for a command in slices of this much wall time, asking between
# them whether to stop (a cancelled goal, a node shutting down) [s].
WAIT_SLICE = 0.05  # [s]


class ControllerSilent(Exception):
    """The outside controller did not command within command_timeout: the run ends with an
    outcome that says so (status TIMEOUT)."""


class ControllerRefused(Exception):
    """The outside controller refused what a run hands it (its robot): the run is refused
    (status REJECTED), its message naming what."""


class Stopped(Exception):
    """A run's should_stop answered True while it waited for a command."""


class CommandSlot:
    """An outside controller's stroke force commands [N], as they arrive: the newest good one,
    how many good ones came, when the last came; and those refused, counted with the reason
    of the last. One slot a run, so that no command of a run before is taken."""

    def __init__(self) -> None:
        self._ready = threading.Condition()
        self._count = 0  # good commands taken in
        self._floor = 0  # of which those before forget(): no answer to any state of the run
        self._force: Optional[float] = None  # [N] the newest good one
        self._at = time.monotonic()  # [s] wall time of the newest, or of the slot's making
        self.refused = 0
        self.last_refusal = ""

    def offer(self, values: Sequence[float]) -> str:
        """A command as it came (a Float64MultiArray's data: one value, the stroke force [N]):
        taken if it is one finite number; else counted, not applied, and the reason returned
        ("" when taken)."""
        values = list(values)
        if len(values) != 1:
            reason = (f"{len(values)} values where one is expected (the stroke force [N], "
                      f"the stroke being the only commanded joint)")
        elif not isinstance(values[0], (int, float)) or not math.isfinite(values[0]):
            reason = f"the stroke force {values[0]!r} is not a finite number"
        else:
            with self._ready:
                self._count += 1
                self._force = float(values[0])
                self._at = time.monotonic()
                self._ready.notify_all()
            return ""
        with self._ready:
            self.refused += 1
            self.last_refusal = reason
        return reason

    def forget(self) -> None:
        """Forget every command so far: the run starts now, and what came before answered
        states of another (a controller slow to drain its queue)."""
        with self._ready:
            self._floor = self._count
            self._force = None
            self._at = time.monotonic()

    def count(self) -> int:
        """Good commands taken in so far."""
        with self._ready:
            return self._count

    def newest(self) -> tuple[Optional[float], float]:
        """The newest good command [N] (None: none yet) and how long ago it came, or the slot
        was made [s of wall time]."""
        with self._ready:
            return self._force, time.monotonic() - self._at

    def after(self, count: int, timeout: float,
              should_stop: Optional[Callable[[], bool]] = None) -> float:
        """The newest command once more than `count` have come [N]: the answer to a state
        sent when `count` had. ControllerSilent after `timeout` [s] of wall time without one,
        Stopped as soon as should_stop says so."""
        deadline = time.monotonic() + timeout
        with self._ready:
            while self._count <= max(count, self._floor):
                left = deadline - time.monotonic()
                if left <= 0.0:
                    raise ControllerSilent(f"no command within {timeout:g} s")
                self._ready.wait(min(left, WAIT_SLICE))
                if should_stop is not None and should_stop():
                    raise Stopped()
            return self._force
