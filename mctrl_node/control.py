"""What goes to the wire and when: the latest command, the timeout, the keepalive.

No ROS here, and every time is ``time.monotonic()`` (injectable for tests), so a jump of
the wall clock changes nothing. ``Drive`` decides the frame for a given moment;
``Writer`` is the one thread that writes control frames: at a steady keepalive rate, at
once when a new command arrives, and at the moment a command times out.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Callable, Optional, Tuple

from . import kinematics, protocol

Clock = Callable[[], float]


SOURCE_NONE = "none"
SOURCE_CTRLCMD = "CtrlCmd"
SOURCE_CMD_VEL = "cmd_vel"
IDLE_MODES = {"brake": protocol.MOTOR_STOP, "free": protocol.MOTOR_FREE}
#: Frame interval while an acceleration limit ramps the speed, s.
RAMP_STEP = 0.02


class Drive:
    """Holds the latest command from either source and turns it into a control frame.

    Sources: per-side motor RPM (``update``, from /CtrlCmd) and body velocity
    (``update_velocity``, from cmd_vel); the most recent valid command drives. Each side
    remembers when it was last set: a side set before the current connection started
    (or before the motors were enabled) counts as 0, so a stale command never restarts
    the wheels. When ``cmd_timeout`` > 0 and no command came for that long, both sides
    go to 0 RPM at once. A side at 0 RPM is in ``idle_mode`` (brake = Stop, free = coast).
    """

    def __init__(self, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: int = protocol.RPM_MAX, cmd_timeout: float = 0.5,
                 front_bumper: bool = True, rear_bumper: bool = True,
                 geometry: Optional[kinematics.Geometry] = None,
                 limits: kinematics.Limits = kinematics.Limits(),
                 idle_mode: str = "brake") -> None:
        if idle_mode not in IDLE_MODES:
            raise ValueError("idle_mode must be one of {}".format(sorted(IDLE_MODES)))
        self.left_dir = left_dir
        self.right_dir = right_dir
        self.max_rpm = min(abs(int(max_rpm)), protocol.RPM_MAX)
        self.cmd_timeout = cmd_timeout
        self.front_bumper = front_bumper
        self.rear_bumper = rear_bumper
        self.geometry = geometry or kinematics.Geometry()
        self.limits = limits
        self.idle_state = IDLE_MODES[idle_mode]
        self._lock = threading.Lock()
        self._left = 0
        self._right = 0
        self._left_stamp = float("-inf")
        self._right_stamp = float("-inf")
        self._target = (0.0, 0.0)           # cmd_vel (v, w) after the velocity limits
        self._vel_stamp = float("-inf")
        self._source = SOURCE_NONE
        self._stamp: Optional[float] = None
        self._enabled = True
        self._enabled_since = float("-inf")
        # the body velocity last sent, which the acceleration limits ramp from
        self._v = 0.0
        self._w = 0.0
        self._ramp_t: Optional[float] = None
        self._ramping = False
        self.commands = 0
        self._stop = protocol.stop_frame(front_bumper, rear_bumper)
        self._idle = protocol.encode_command(0, 0, left_state=self.idle_state,
                                             right_state=self.idle_state,
                                             front_bumper=front_bumper, rear_bumper=rear_bumper)
        self._free = protocol.encode_command(0, 0, left_state=protocol.MOTOR_FREE,
                                             right_state=protocol.MOTOR_FREE,
                                             front_bumper=front_bumper, rear_bumper=rear_bumper)

    def clamp(self, rpm: int) -> int:
        """Clamp one side's requested RPM to +-max_rpm."""
        return max(-self.max_rpm, min(self.max_rpm, int(rpm)))

    # --- commands in ---------------------------------------------------------------------
    def update(self, left: Optional[int], right: Optional[int], stamp: float) -> bool:
        """Store a per-side RPM command received at ``stamp``; None leaves that side as it
        was. False (ignored) while the motors are disabled."""
        with self._lock:
            if not self._enabled:
                return False
            if self._source != SOURCE_CTRLCMD:
                # Switching from cmd_vel: the side not named starts from 0, not from an
                # RPM that cmd_vel never asked for.
                self._left_stamp = self._right_stamp = float("-inf")
            if left is not None:
                self._left = self.clamp(left)
                self._left_stamp = stamp
            if right is not None:
                self._right = self.clamp(right)
                self._right_stamp = stamp
            self._source = SOURCE_CTRLCMD
            self._stamp = stamp
            self.commands += 1
        return True

    def update_velocity(self, v: float, w: float, stamp: float) -> bool:
        """Store a body velocity command (m/s, rad/s). False (ignored) if it is not finite
        or the motors are disabled."""
        if not (math.isfinite(v) and math.isfinite(w)):
            return False
        with self._lock:
            if not self._enabled:
                return False
            self._target = kinematics.limit_velocity(v, w, self.limits)
            self._vel_stamp = stamp
            self._source = SOURCE_CMD_VEL
            self._stamp = stamp
            self.commands += 1
        return True

    def set_enabled(self, enabled: bool, stamp: float) -> None:
        """Disabled: both sides Free (coast) and every command ignored. Enabled again:
        the sides stay at 0 until a command newer than ``stamp`` arrives."""
        with self._lock:
            if enabled and not self._enabled:
                self._enabled_since = stamp
            self._enabled = enabled

    # --- state -------------------------------------------------------------------------
    @property
    def enabled(self) -> bool:
        return self._enabled

    @property
    def source(self) -> str:
        """Which topic drives: CtrlCmd, cmd_vel or none."""
        return self._source

    def last_command_time(self) -> Optional[float]:
        return self._stamp

    def timed_out(self, now: float) -> bool:
        """True while the timeout holds the robot (a command came, then nothing for long)."""
        stamp = self._stamp
        return (self.cmd_timeout > 0 and stamp is not None
                and now - stamp >= self.cmd_timeout)

    def deadline(self, now: float) -> Optional[float]:
        """The next moment the frame changes by itself: a ramp step or the timeout."""
        stamp = self._stamp
        out: Optional[float] = None
        if self.cmd_timeout > 0 and stamp is not None and stamp + self.cmd_timeout > now:
            out = stamp + self.cmd_timeout
        if self._ramping and self._ramp_t is not None:
            step = self._ramp_t + RAMP_STEP
            out = step if out is None else min(out, step)
        return out

    # --- frame out ---------------------------------------------------------------------
    def sides(self, now: float, connected_since: Optional[float]) -> Tuple[int, int]:
        """The RPM per side as commanded (before the direction arguments) at ``now``.

        Advances the acceleration ramp of a cmd_vel command: call it once per frame sent.
        """
        since = float("inf") if connected_since is None else connected_since
        since = max(since, self._enabled_since)
        with self._lock:
            live = (self._enabled and self._stamp is not None and not self.timed_out(now))
            if live and self._source == SOURCE_CMD_VEL and self._vel_stamp >= since:
                return self._ramp(now)
            self._ramping = False
            self._ramp_t = now
            left = right = 0
            if live and self._source == SOURCE_CTRLCMD:
                left = self._left if self._left_stamp >= since else 0
                right = self._right if self._right_stamp >= since else 0
            self._v, self._w = self.geometry.twist_for(left, right)
        return left, right

    def _ramp(self, now: float) -> Tuple[int, int]:
        # A ramp under way continues from its last step; a new one starts when its
        # command arrived, not at the keepalive frame before it.
        start = self._ramp_t if self._ramp_t is not None else now
        if not self._ramping:
            start = max(start, self._vel_stamp)
        dt = min(max(now - start, 0.0), 0.5)
        self._ramp_t = now
        tv, tw = self._target
        v, w = kinematics.limit_acceleration(self._v, self._w, tv, tw, dt, self.limits)
        self._v, self._w = v, w
        self._ramping = (v, w) != (tv, tw)
        left, right = kinematics.saturate(*self.geometry.rpm_for(v, w), self.max_rpm)
        return int(round(left)), int(round(right))

    def frame(self, now: float, connected_since: Optional[float]) -> bytes:
        """The control frame to send at ``now``."""
        if not self._enabled:
            return self._free
        left, right = self.sides(now, connected_since)
        if left == 0 and right == 0:
            return self._idle
        idle = self.idle_state
        return protocol.encode_command(
            left * self.left_dir, right * self.right_dir,
            left_state=protocol.motor_state_for(left, idle),
            right_state=protocol.motor_state_for(right, idle),
            front_bumper=self.front_bumper, rear_bumper=self.rear_bumper)

    def stop_frame(self) -> bytes:
        """Both sides braked at 0 RPM: what the node sends on exit, whatever idle_mode."""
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

    def step(self, now: float) -> bytes:
        """Compute and write the frame for ``now`` (one iteration, also for tests)."""
        frame = self.drive.frame(now, self._connected_since())
        self._write(frame)
        self.last_sent = now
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
