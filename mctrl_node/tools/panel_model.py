"""What ``mctrl-tool panel`` knows and decides, without curses: keys -> commands, and
the feedback shown (no ROS).

``DriveControl`` turns keys into per-side RPM commands through the core's ``Drive``,
whose command timeout is the dead-man (no drive key for ``DEADMAN`` s: stop).
``FeedbackView`` keeps the latest frame, the wheel speeds it implies, the frame rate and
the data log that ``c`` clears and ``s`` saves. ``MotionView`` says why the chassis will
not move, from the feedback and the panel's own commands: it runs the node's stall watch
with the robot's settings (``-c``, ``NAME:=VALUE``), so a blocked wheel stops the
panel's drive as it would stop the node's.
"""
from __future__ import annotations

import collections
import datetime
import os
import threading
import time
from typing import Deque, List, Optional, Tuple

from ..common.driver import geometry_of, make_odometry
from ..core import motion
from ..core import protocol as p
from ..core.command import Drive
from ..core.settings import Settings
from ..core.stall import StallWatch
from .capture import feedback_text
from .feed import LatestFeedback

#: No drive key for this long: stop (terminal key repeat keeps a held key alive), s.
DEADMAN = 0.5
SPEED_STEPS = (50, 100, 200, 300, 500, 800, 1000, 1500, 2000, 3000)
DEFAULT_STEP = 100
LOG_LINES = 5000
#: Key -> (left, right) in speed steps: forward, back, turn on the spot.
#: The node's defaults, for a panel given no parameters.
DEFAULTS = Settings()
DRIVE_KEYS = {"up": (1, 1), "down": (-1, -1), "left": (-1, 1), "right": (1, -1)}


def stamp_now() -> str:
    """Wall-clock time of day with milliseconds, for the data log a person reads."""
    return datetime.datetime.now().strftime("%H:%M:%S.%f")[:-3]


class DriveControl:
    """The command the panel sends, and the switches that shape its frames. The keys
    drive addresses 100 and 101 as a /CtrlCmd does (the settings' directions applied)."""

    def __init__(self, settings: Settings = DEFAULTS) -> None:
        self.settings = settings
        self.step = DEFAULT_STEP
        self.latched = False
        self.idle_mode = "brake"
        self.front_bumper = settings.front_bumper
        self.rear_bumper = settings.rear_bumper
        self.sides: Tuple[int, int] = (0, 0)
        self._stamp: Optional[float] = None
        self.drive = self._make_drive()

    def _make_drive(self) -> Drive:
        s = self.settings
        drive = Drive(left_dir=s.left_dir, right_dir=s.right_dir, max_rpm=s.max_rpm,
                      cmd_timeout=0.0 if self.latched else DEADMAN,
                      front_bumper=self.front_bumper, rear_bumper=self.rear_bumper,
                      idle_mode=self.idle_mode, geometry=geometry_of(s),
                      swap_sides=s.swap_sides)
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
    """The latest feedback (``feed.LatestFeedback``), the raw wheel speeds, and the
    data log; fed by the reader."""

    def __init__(self, settings: Settings = DEFAULTS) -> None:
        self.mm_per_count = settings.mm_per_count
        self.latest = LatestFeedback()
        self.speeds: Tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self.log: Deque[str] = collections.deque(maxlen=LOG_LINES)
        self.motion = MotionView(settings)
        self._last_t: Optional[float] = None
        self._lock = threading.Lock()

    @property
    def last(self) -> Optional[p.Feedback]:
        return self.latest.last

    def __call__(self, fb: p.Feedback, t: float) -> None:
        last = self.latest.last
        with self._lock:
            if last is not None and self._last_t is not None and t > self._last_t:
                dt = t - self._last_t
                self.speeds = tuple(p.encoder_delta(n, o) * self.mm_per_count / 1000.0 / dt
                                    for n, o in zip(fb.encoders, last.encoders))
            self._last_t = t
            self.log.append(stamp_now() + " " + feedback_text(fb))
        self.latest(fb, t)

    def note(self, text: str) -> None:
        """A line of the panel's own (the link's state) in the data log."""
        with self._lock:
            self.log.append(stamp_now() + " -- " + text)

    def rate(self, now: float) -> float:
        return self.latest.rate(now)

    def age(self, now: float) -> float:
        """Seconds since the latest frame (inf before the first)."""
        return self.latest.age(now)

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
    """The panel's motion line: the node's stall watch over the panel's commands and
    the odometry of the frames, with the settings' directions, ``swap_sides`` and
    thresholds, so the panel and the node judge a wheel alike."""

    #: How the panel's way back from a stall reads: space is a zero command.
    VOICE = motion.Voice(unstall="press space (stop)")

    def __init__(self, settings: Settings = DEFAULTS) -> None:
        s = self.settings = settings
        self.stall = StallWatch(s.stall_rpm, s.stall_timeout)
        self.odometry = make_odometry(s)

    def on_frame(self, drive: Drive, fb: p.Feedback, t: float) -> Optional[str]:
        """One frame (the reader's thread): the stall's sentence when the drive stalled
        now (send its stop frame), else None."""
        self.odometry.update(fb.encoders, t)
        stall = self.stall.on_frame(t, drive, self.odometry)
        return None if stall is None else stall.sentence()

    def line(self, drive: Drive, fb: Optional[p.Feedback], linked: bool, fresh: bool,
             bumpers: Tuple[bool, bool]) -> str:
        """``can move``, or the reasons and what to do; ``fresh``: ``health.fresh``."""
        inputs = motion.from_feedback(fb, linked, fresh, drive.gate,
                                      self.stall.sentence(drive), bumpers)
        return motion.line(motion.assess(inputs, self.VOICE, self.settings.port))
