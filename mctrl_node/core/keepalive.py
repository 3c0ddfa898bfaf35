"""Control frames: at once on a command, as keepalive, and at the timeout.

No ROS; every time is ``time.monotonic()`` (injectable for tests). The controller stops
by itself after 500 ms without a frame, so frames go out at a steady rate whatever ROS
does, at once when a new command arrives (from the thread that brings it), and at the
instant a command times out.

A fault of the program's own in the writer's thread (building or writing a frame) goes to
``on_fault``: the node's ``faults.FaultWatch`` counts it and the writer goes on at its
next tick. A writer without one (the panel's) takes the first as its end: the stop frame
written, the writer stopped, ``fault`` saying why.
"""
from __future__ import annotations

import logging
import threading
import time
from typing import Callable, Optional

from . import protocol
from .command import Drive
from .faults import one_line

Clock = Callable[[], float]
LOG = logging.getLogger(__name__)


class KeepaliveWriter:
    """Writes the control frames: a command at once, from the thread that brings it; a
    keepalive frame every ``1/rate`` s on a fixed schedule from its own thread; and one
    at the instant the command times out or the acceleration ramp takes its next step.

    ``min_gap`` is one frame's time on the wire: the line is never given more than one
    frame to hold behind the one it is sending, so a flood cannot outrun it. A command
    that would be a second frame waiting is left to the writer thread, which sends the
    latest command when the line has room. (A command right after a keepalive goes at
    once: it leaves the wire just behind it, as early as it could.)
    """

    def __init__(self, drive: Drive, write: Callable[[bytes], bool],
                 connected_since: Callable[[], Optional[float]], *, rate: float = 10.0,
                 min_gap: float = 0.0, clock: Clock = time.monotonic,
                 on_fault: Optional[Callable[[BaseException], None]] = None) -> None:
        if rate <= 0:
            raise ValueError("keepalive rate must be > 0")
        self.drive = drive
        self._write = write
        self._connected_since = connected_since
        self.period = 1.0 / rate
        self.min_gap = min_gap
        self._clock = clock
        self._on_fault = on_fault
        #: The fault that ended a writer without ``on_fault``: its one line, "" if none.
        self.fault = ""
        self._lock = threading.Lock()       # one frame at a time, whichever thread sends
        self._wake = threading.Event()
        self._stopping = False
        self._pending = False               # a command waits for the line to have room
        self._waiting_until = float("inf")  # what the writer thread sleeps until
        self._line_free = float("-inf")     # when the line has sent all we gave it
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="mctrl-writer", daemon=True)
        self._thread.start()

    def poke(self) -> None:
        """A new command arrived: write it now, from this thread (no hand-off to the writer
        thread, which only wakes when the command moved its next deadline earlier)."""
        now = self._clock()
        with self._lock:
            if self._stopping:
                return
            if now < self._room_at():
                self._pending = True
            else:
                self._send_locked(now)
                deadline = self.drive.deadline(now)
                if deadline is None or deadline >= self._waiting_until:
                    return
        self._wake.set()

    def stop(self, timeout: float = 2.0) -> None:
        with self._lock:
            self._stopping = True
        self._wake.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def send(self, now: float) -> bytes:
        """Compute and write the frame for ``now`` (one iteration, also for tests)."""
        with self._lock:
            return self._send_locked(now)

    def _send_locked(self, now: float) -> bytes:
        frame = self.drive.frame(now, self._connected_since())
        self._write(frame)
        self._line_free = max(now, self._line_free) + self.min_gap
        self._pending = False
        return frame

    def _room_at(self) -> float:
        """When the line holds no more than the frame it is sending."""
        return self._line_free - self.min_gap

    def _run(self) -> None:
        next_tick = self._clock()
        while not self._stopping:
            try:
                next_tick = self._tick(next_tick)
            except Exception as err:   # the writer's guard: see _faulted
                self._faulted(err)
                self._wake.wait(self.period)   # that frame dropped: go on a period later
                self._wake.clear()
                next_tick = self._clock()

    def _faulted(self, err: BaseException) -> None:
        """A fault in the writer's thread: ``on_fault``'s; without one, the end of the
        writer, with a stop frame written in place of the frame it could not send."""
        if self._on_fault is not None:
            self._on_fault(err)
            return
        self.fault = one_line(err)
        LOG.error("internal fault in the frame writer: %s: sending the stop frame and "
                  "stopping", self.fault, exc_info=err)
        with self._lock:
            self._stopping = True
            self._write(protocol.stop_frame())

    def _tick(self, next_tick: float) -> float:
        """Wait for the next frame's moment and send it; the keepalive tick after it."""
        clock = self._clock
        now = clock()
        due = self._due(next_tick, now)
        if now < due:
            self._waiting_until = due
            poked = self._wake.wait(due - now)
            self._wake.clear()
            self._waiting_until = float("inf")
            if poked:
                return next_tick         # a command moved the schedule: look again
            now = clock()                # the moment has come (a timeout's deadline
        with self._lock:                 # is gone once reached: do not look again)
            if self._stopping:
                return next_tick
            self._send_locked(now)
        if now >= next_tick:
            next_tick += self.period
            if next_tick <= now:  # fell behind (machine stalled): no burst of catch-up
                next_tick = now + self.period
        return next_tick

    def _due(self, next_tick: float, now: float) -> float:
        """The next frame's moment: the keepalive tick, the drive's own deadline, or when
        the line has room for a pending command; never before the line has room."""
        due = next_tick
        deadline = self.drive.deadline(now)
        if deadline is not None and deadline < due:
            due = deadline
        room = self._room_at()
        if self._pending:
            due = min(due, room)
        return max(due, room)
