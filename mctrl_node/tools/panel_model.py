"""What ``mctrl-tool panel`` knows and decides, without curses: keys -> commands, and
the feedback shown (no ROS).

``DriveControl`` turns keys into per-side RPM commands through the core's ``Drive``,
whose command timeout is the dead-man (no drive key for ``DEADMAN`` s: stop).
``FeedbackView`` keeps the latest frame, the wheel speeds it implies, the frame rate and
the data log that ``c`` clears and ``s`` saves. ``MotionView`` says why the chassis will
not move, from the feedback and the panel's own commands: it runs the node's stall rule
over them, so a blocked wheel stops the panel's drive as it would stop the node's.
"""
from __future__ import annotations

import collections
import datetime
import os
import threading
import time
from typing import Deque, List, Optional, Sequence, Tuple

from ..core import chassis, kinematics, motion
from ..core import protocol as p
from ..core.command import Drive
from ..core.settings import Settings
from ..core.stall import StallRule
from .capture import feedback_text

#: No drive key for this long: stop (terminal key repeat keeps a held key alive), s.
DEADMAN = 0.5
SPEED_STEPS = (50, 100, 200, 300, 500, 800, 1000, 1500, 2000, 3000)
DEFAULT_STEP = 100
LOG_LINES = 5000
#: Key -> (left, right) in speed steps: forward, back, turn on the spot.
DRIVE_KEYS = {"up": (1, 1), "down": (-1, -1), "left": (-1, 1), "right": (1, -1)}


def stamp_now() -> str:
    """Wall-clock time of day with milliseconds, for the data log a person reads."""
    return datetime.datetime.now().strftime("%H:%M:%S.%f")[:-3]


class DriveControl:
    """The command the panel sends, and the switches that shape its frames."""

    def __init__(self) -> None:
        self.step = DEFAULT_STEP
        self.latched = False
        self.idle_mode = "brake"
        self.front_bumper = True
        self.rear_bumper = True
        self.sides: Tuple[int, int] = (0, 0)
        self._stamp: Optional[float] = None
        self.drive = self._make_drive()

    def _make_drive(self) -> Drive:
        drive = Drive(cmd_timeout=0.0 if self.latched else DEADMAN,
                      front_bumper=self.front_bumper, rear_bumper=self.rear_bumper,
                      idle_mode=self.idle_mode)
        if self._stamp is not None:
            drive.set_wheel_rpm(*self.sides, stamp=self._stamp)
        return drive

    def command(self, direction: str, now: float) -> bool:
        """A drive key (``DRIVE_KEYS``) or ``stop``; True when the sides changed."""
        left, right = (0, 0) if direction == "stop" else DRIVE_KEYS[direction]
        sides = (left * self.step, right * self.step)
        changed = sides != self.sides or self.drive.timed_out(now)
        self.sides, self._stamp = sides, now
        self.drive.set_wheel_rpm(*sides, stamp=now)
        return changed

    def faster(self, up: bool) -> None:
        i = SPEED_STEPS.index(self.step) + (1 if up else -1)
        self.step = SPEED_STEPS[max(0, min(len(SPEED_STEPS) - 1, i))]

    def toggle(self, switch: str) -> Drive:
        """Flip ``latched``, ``idle_mode``, ``front_bumper`` or ``rear_bumper``; returns the
        Drive that now shapes the frames."""
        if switch == "idle_mode":
            self.idle_mode = "free" if self.idle_mode == "brake" else "brake"
        else:
            setattr(self, switch, not getattr(self, switch))
        self.drive = self._make_drive()
        return self.drive


class FeedbackView:
    """The latest feedback, wheel speeds, frames/s and the data log; fed by the reader."""

    def __init__(self, mm_per_count: float = chassis.MM_PER_COUNT) -> None:
        self.mm_per_count = mm_per_count
        self.last: Optional[p.Feedback] = None
        self.speeds: Tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self.count = 0
        self.log: Deque[str] = collections.deque(maxlen=LOG_LINES)
        self.motion = MotionView()
        self._times: Deque[float] = collections.deque(maxlen=300)
        self._last_t: Optional[float] = None
        self._lock = threading.Lock()

    def __call__(self, fb: p.Feedback, t: float) -> None:
        with self._lock:
            if self.last is not None and self._last_t is not None and t > self._last_t:
                dt = t - self._last_t
                self.speeds = tuple(p.encoder_delta(n, o) * self.mm_per_count / 1000.0 / dt
                                    for n, o in zip(fb.encoders, self.last.encoders))
            self.last, self._last_t = fb, t
            self.count += 1
            self._times.append(t)
            self.log.append(stamp_now() + " " + feedback_text(fb))

    def note(self, text: str) -> None:
        """A line of the panel's own (the link's state) in the data log."""
        with self._lock:
            self.log.append(stamp_now() + " -- " + text)

    def rate(self, now: float) -> float:
        with self._lock:
            return float(sum(1 for t in self._times if now - t <= 1.0))

    def age(self, now: float) -> float:
        """Seconds since the latest frame (inf before the first)."""
        with self._lock:
            return now - self._times[-1] if self._times else float("inf")

    def clear(self) -> None:
        with self._lock:
            self.log.clear()

    def lines(self, count: int) -> List[str]:
        with self._lock:
            return list(self.log)[-count:] if count > 0 else []

    def save(self, folder: str = ".") -> Tuple[str, int]:
        """Write the data log to a timestamped file; returns its path and line count."""
        name = time.strftime("mctrl-panel-%Y%m%d-%H%M%S.log")
        path = os.path.abspath(os.path.join(folder, name))
        with self._lock:
            lines = list(self.log)
        with open(path, "w", encoding="utf-8") as f:
            f.write("".join(line + "\n" for line in lines))
        return path, len(lines)


class MotionView:
    """The panel's motion line; the stall rule over its commands (addresses 100 and 101,
    as the panel drives them) and the wheel speeds the feedback implies."""

    #: How the panel's way back from a stall reads: space is a zero command.
    TEXTS = {motion.STALLED: "stalled: {stall}; stopped: free the wheel, then space (stop)"}

    def __init__(self, geometry: kinematics.Geometry = kinematics.Geometry()) -> None:
        s = Settings()
        self.rule = StallRule(s.stall_rpm, s.stall_timeout)
        self.feedback_timeout = s.feedback_timeout
        self.rpm_per_m_s = 60.0 / geometry.m_per_motor_rev
        self.stall = ""

    def on_frame(self, drive: Drive, speeds: Sequence[float], t: float) -> bool:
        """One frame (the reader's thread): True when the drive stalled now (send its stop
        frame)."""
        got = self.rule.update(t, drive.last_sides, [v * self.rpm_per_m_s for v in speeds])
        if got is None or drive.gate.stalled:
            return False
        drive.stall()
        self.stall = got.sentence()
        return True

    def line(self, drive: Drive, fb: Optional[p.Feedback], linked: bool, age: float,
             bumpers: Tuple[bool, bool]) -> str:
        """``can move``, or the reasons and what to do."""
        heard = age <= self.feedback_timeout
        inputs = motion.from_feedback(fb, linked, heard, drive.gate, self.stall, bumpers)
        return motion.line(motion.assess(inputs, self.TEXTS))
