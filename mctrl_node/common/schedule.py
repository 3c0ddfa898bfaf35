"""When /diagnostics is published: every period, and at once when the link's level
changes. ROS-free; each node hands it the function that publishes.

The thread sleeps until the next period or the moment the feedback would go stale,
whichever is first, and is woken when the port opens or closes and by the first frame
after an ERROR. A controller gone silent shows ERROR at ``~feedback_timeout``.

A fault of the program's own in a tick goes to ``on_fault`` (the node's
``faults.FaultWatch``; without one, it ends the thread); that tick is dropped and the
next one tried ``FAULT_RETRY`` later, not a whole period: the motion state it keeps must
not go stale behind one.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional

from ..core import health
from .status import OK, Tasks

#: Past the stale moment, so the check that wakes for it finds the feedback stale, s.
STALE_MARGIN = 0.005
#: The shortest diagnostics period honoured, s.
MIN_PERIOD = 0.1
#: After a tick that faulted, the next one is tried this soon, s.
FAULT_RETRY = 0.2


class Schedule:
    """Calls ``publish()`` from a thread of its own, every ``period`` and on a change
    of the link's level. ``start``, ``poke`` (the level may have changed), ``stop``."""

    def __init__(self, tasks: Tasks, period: float, feedback_timeout: float,
                 publish: Callable[[], None],
                 on_fault: Optional[Callable[[BaseException], None]] = None) -> None:
        self.tasks = tasks
        self._on_fault = on_fault
        self.period = max(MIN_PERIOD, period)
        self.feedback_timeout = feedback_timeout
        self._publish = publish
        self.level: Optional[int] = None
        self._stopping = False
        self._wake = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="mctrl-diagnostics",
                                        daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stopping = True
        self._wake.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def poke(self) -> None:
        """The link's level may have changed (port opened or closed, feedback back)."""
        self._wake.set()

    def on_frame(self) -> None:
        """Per feedback frame, from the reader: wake the thread if this ends an ERROR."""
        if self.level != OK:
            self._wake.set()

    def _run(self) -> None:
        next_update = time.monotonic()
        while not self._stopping:
            self._wake.clear()       # before looking: a poke from now on is not lost
            try:
                next_update = self._tick(next_update)
                wait = min(next_update, self._stale_at()) - time.monotonic()
            except Exception as err:   # the tick's guard: dropped, tried again soon
                if self._on_fault is None:
                    raise
                self._on_fault(err)
                self.level = None      # the next tick publishes, whatever the level
                wait = FAULT_RETRY
            self._wake.wait(max(0.0, wait))

    def _tick(self, next_update: float) -> float:
        """Publish when the level changed or a period passed; the next period's end."""
        now = time.monotonic()
        level = self.tasks.link_level()[0]
        if level != self.level or now >= next_update:
            self.level = level
            next_update = now + self.period
            self._publish()
        return next_update

    def _stale_at(self) -> float:
        """When the link turns ERROR for silence if no frame comes (inf: it is not OK)."""
        if self.level != OK:
            return float("inf")
        return health.stale_at(self.tasks.link.heard_at(), self.feedback_timeout) + STALE_MARGIN
