"""What goes to the wire and when: the latest command, the timeout, the keepalive.

No ROS here, and every time is ``time.monotonic()`` (injectable for tests), so a jump of
the wall clock changes nothing. ``Drive`` decides the frame for a given moment;
``Writer`` is the one thread that writes control frames: at a steady keepalive rate, at
once when a new command arrives, and at the moment a command times out.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional, Tuple

from . import protocol

Clock = Callable[[], float]


class Drive:
    """Holds the latest per-side command and turns it into a control frame.

    Each side remembers when it was last set. A side set before the current connection
    started counts as 0, so a stale command never restarts the wheels after a reconnect.
    When ``cmd_timeout`` > 0 and no command came for that long, both sides go to 0 RPM,
    Stop state.
    """

    def __init__(self, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: int = protocol.RPM_MAX, cmd_timeout: float = 0.5,
                 front_bumper: bool = True, rear_bumper: bool = True) -> None:
        self.left_dir = left_dir
        self.right_dir = right_dir
        self.max_rpm = min(abs(int(max_rpm)), protocol.RPM_MAX)
        self.cmd_timeout = cmd_timeout
        self.front_bumper = front_bumper
        self.rear_bumper = rear_bumper
        self._lock = threading.Lock()
        self._left = 0
        self._right = 0
        self._left_stamp = float("-inf")
        self._right_stamp = float("-inf")
        self._stamp: Optional[float] = None
        self.commands = 0
        self._stop = protocol.stop_frame(front_bumper, rear_bumper)

    def clamp(self, rpm: int) -> int:
        """Clamp one side's requested RPM to +-max_rpm."""
        return max(-self.max_rpm, min(self.max_rpm, int(rpm)))

    def update(self, left: Optional[int], right: Optional[int], stamp: float) -> None:
        """Store a command received at ``stamp``; None leaves that side as it was."""
        with self._lock:
            if left is not None:
                self._left = self.clamp(left)
                self._left_stamp = stamp
            if right is not None:
                self._right = self.clamp(right)
                self._right_stamp = stamp
            self._stamp = stamp
            self.commands += 1

    def last_command_time(self) -> Optional[float]:
        return self._stamp

    def timed_out(self, now: float) -> bool:
        """True while the timeout holds the robot (a command came, then nothing for long)."""
        stamp = self._stamp
        return (self.cmd_timeout > 0 and stamp is not None
                and now - stamp >= self.cmd_timeout)

    def deadline(self, now: float) -> Optional[float]:
        """When the running command times out, if that is still ahead."""
        stamp = self._stamp
        if self.cmd_timeout <= 0 or stamp is None:
            return None
        end = stamp + self.cmd_timeout
        return end if end > now else None

    def sides(self, now: float, connected_since: Optional[float]) -> Tuple[int, int]:
        """The RPM per side as commanded (before the direction arguments)."""
        if self._stamp is None or self.timed_out(now):
            return 0, 0
        since = float("inf") if connected_since is None else connected_since
        with self._lock:
            left = self._left if self._left_stamp >= since else 0
            right = self._right if self._right_stamp >= since else 0
        return left, right

    def frame(self, now: float, connected_since: Optional[float]) -> bytes:
        """The control frame to send at ``now``."""
        left, right = self.sides(now, connected_since)
        if left == 0 and right == 0:
            return self._stop
        return protocol.encode_command(left * self.left_dir, right * self.right_dir,
                                       front_bumper=self.front_bumper,
                                       rear_bumper=self.rear_bumper)

    def stop_frame(self) -> bytes:
        return self._stop


class Writer:
    """The one thread that writes control frames to the link.

    ``poke()`` sends the current command at once (no earlier than ``min_gap`` after the
    previous frame, so a command flood cannot outrun the line); besides, a keepalive
    frame goes out every ``1/rate`` s on a fixed schedule, and one at the instant the
    command times out.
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
        self.frames_sent = 0
        self.last_sent: Optional[float] = None
        self.last_frame: Optional[bytes] = None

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

    def step(self, now: float) -> bytes:
        """Compute and write the frame for ``now`` (one iteration, also for tests)."""
        frame = self.drive.frame(now, self._connected_since())
        if self._write(frame):
            self.frames_sent += 1
        self.last_sent = now
        self.last_frame = frame
        return frame

    def _run(self) -> None:
        clock = self._clock
        next_tick = clock()
        while not self._stopping:
            now = clock()
            due = next_tick
            deadline = self.drive.deadline(now)
            if deadline is not None and deadline < due:
                due = deadline
            if due > now:
                self._wake.wait(due - now)
            self._wake.clear()
            if self._stopping:
                break
            now = clock()
            if self.last_sent is not None and now - self.last_sent < self.min_gap:
                time.sleep(self.min_gap - (now - self.last_sent))
                now = clock()
            self.step(now)
            if now >= next_tick:
                next_tick += self.period
                if next_tick <= now:  # fell behind (machine stalled): no burst of catch-up
                    next_tick = now + self.period
