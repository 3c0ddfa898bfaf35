"""The one thread that writes control frames: at once on a command, and as keepalive.

No ROS; every time is ``time.monotonic()`` (injectable for tests). The controller stops
by itself after 500 ms without a frame, so frames go out at a steady rate whatever ROS
does, at once when a new command arrives, and at the instant a command times out.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional

from .command import Drive

Clock = Callable[[], float]


class KeepaliveWriter:
    """The one thread that writes control frames to the link.

    ``poke()`` sends the current command at once (no earlier than ``min_gap`` after the
    previous frame, so a command flood cannot outrun the line); besides, a keepalive
    frame goes out every ``1/rate`` s on a fixed schedule, and one at the instant the
    command times out or the acceleration ramp takes its next step.
    """

    def __init__(self, drive: Drive, write: Callable[[bytes], bool],
                 connected_since: Callable[[], Optional[float]], *, rate: float = 10.0,
                 min_gap: float = 0.0, clock: Clock = time.monotonic) -> None:
        if rate <= 0:
            raise ValueError("keepalive rate must be > 0")
        self.drive = drive
        self._write = write
        self._connected_since = connected_since
        self.period = 1.0 / rate
        self.min_gap = min_gap
        self._clock = clock
        self._wake = threading.Event()
        self._stopping = False
        self._thread: Optional[threading.Thread] = None
        self.last_sent: Optional[float] = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="mctrl-writer", daemon=True)
        self._thread.start()

    def poke(self) -> None:
        """A new command arrived: send it now."""
        self._wake.set()

    def stop(self, timeout: float = 2.0) -> None:
        self._stopping = True
        self._wake.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def send(self, now: float) -> bytes:
        """Compute and write the frame for ``now`` (one iteration, also for tests)."""
        frame = self.drive.frame(now, self._connected_since())
        self._write(frame)
        self.last_sent = now
        return frame

    def _run(self) -> None:
        clock = self._clock
        next_tick = clock()
        while not self._stopping:
            self._wait_until(next_tick)
            if self._stopping:
                break
            now = clock()
            if self.last_sent is not None and now - self.last_sent < self.min_gap:
                time.sleep(self.min_gap - (now - self.last_sent))
                now = clock()
            self.send(now)
            if now >= next_tick:
                next_tick += self.period
                if next_tick <= now:  # fell behind (machine stalled): no burst of catch-up
                    next_tick = now + self.period

    def _wait_until(self, next_tick: float) -> None:
        """Sleep until the keepalive tick, the drive's own deadline, or a poke."""
        now = self._clock()
        due = next_tick
        deadline = self.drive.deadline(now)
        if deadline is not None and deadline < due:
            due = deadline
        if due > now:
            self._wake.wait(due - now)
        self._wake.clear()
