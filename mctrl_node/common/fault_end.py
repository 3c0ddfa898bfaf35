"""What a node does when a fault of its own is lasting (``core.faults``): it stops the
chassis at once and ends, so that respawn starts it afresh, rather than run on with a
thread that no longer does its work.

ROS-free. Called from the thread whose fault made it lasting: every command refused
(the gate's ``fault``) and the stop frame written by the link itself, since the writer
may be what broke; then, on a thread of its own (none of it may wait on the broken
one), ``internal_fault`` on motion_state and /diagnostics, and ``on_fatal``, the
generation's way to end: a shutdown, a signal to its main thread, a managed node's
failed transition.
"""
from __future__ import annotations

import threading
from typing import Callable, Optional, Sequence

from ..core.command import Drive
from ..core.faults import one_line
from ..core.link import SerialLink


class FaultEnd:
    """The end of a node for a lasting fault; ``on_fatal`` is set by the generation."""

    def __init__(self, drive: Drive, link: SerialLink, stop: bytes,
                 say: Callable[[str], None], report: Sequence[Callable[[], object]]) -> None:
        self.drive, self.link, self.stop = drive, link, stop
        self._say = say
        self._report = report
        self.on_fatal: Callable[[str], None] = lambda line: None
        self._thread: Optional[threading.Thread] = None

    def __call__(self, where: str, line: str) -> None:
        """``FaultWatch.on_lasting``: the fault of ``where``, ``line``, came back."""
        self.drive.gate.fault = "{}: {}".format(where, line)
        self.link.write(self.stop)
        self._thread = threading.Thread(target=self._end, name="mctrl-fault", daemon=True)
        self._thread.start()

    def _end(self) -> None:
        fault = self.drive.gate.fault
        self._say("internal fault in {} came back: the chassis is stopped, commands are "
                  "refused, and the node exits".format(fault))
        for report in self._report:
            try:
                report()
            except Exception as err:   # what broke may be these too: the end goes on
                self._say("while stopping for the internal fault: {}".format(one_line(err)))
        self.on_fatal(fault)

    def join(self, timeout: float = 2.0) -> None:
        """Wait for the end's own thread (not from it)."""
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout)
