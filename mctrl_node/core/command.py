"""The latest command from either source, and the control frame it means at a moment.

No ROS here, and every time is ``time.monotonic()`` (passed in), so a jump of the wall
clock changes nothing. ``Drive`` stores commands; ``keepalive.KeepaliveWriter`` asks it
for the frame to send.
"""
from __future__ import annotations

import math
import threading
from typing import NamedTuple, Optional, Tuple

from . import kinematics, protocol
from .ramp import AccelerationRamp

SOURCE_NONE = "none"
SOURCE_CTRLCMD = "CtrlCmd"
SOURCE_CMD_VEL = "cmd_vel"
SOURCE_JOINTS = "joint_commands"
#: The sources that store a body velocity (limited and ramped alike).
VELOCITY_SOURCES = (SOURCE_CMD_VEL, SOURCE_JOINTS)
IDLE_MODES = {"brake": protocol.MOTOR_STOP, "free": protocol.MOTOR_FREE}
NEVER = float("-inf")


class SideCommand(NamedTuple):
    """One side's motor RPM as commanded, and when it was set."""

    rpm: int
    stamp: float


class Drive:
    """Holds the latest command from either source and turns it into a control frame.

    Sources: per-side motor RPM (``set_wheel_rpm``, from /CtrlCmd) and body velocity
    (``set_body_velocity``, from cmd_vel); the most recent valid command drives. A side
    set before the current connection started (or before the motors were enabled)
    counts as 0, so a stale command never restarts the wheels. When ``cmd_timeout`` > 0
    and no command came for that long, both sides go to 0 RPM at once. A side at 0 RPM
    is in ``idle_mode`` (brake = Stop, free = coast).
    """

    def __init__(self, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: int = protocol.RPM_MAX, cmd_timeout: float = 0.5,
                 front_bumper: bool = True, rear_bumper: bool = True,
                 geometry: Optional[kinematics.Geometry] = None,
                 limits: kinematics.Limits = kinematics.Limits(),
                 idle_mode: str = "brake") -> None:
        if idle_mode not in IDLE_MODES:
            raise ValueError("idle_mode must be one of {}".format(sorted(IDLE_MODES)))
        self.dirs = (left_dir, right_dir)
        self.max_rpm = min(abs(int(max_rpm)), protocol.RPM_MAX)
        self.cmd_timeout = cmd_timeout
        self.bumpers = {"front_bumper": front_bumper, "rear_bumper": rear_bumper}
        self.geometry = geometry or kinematics.Geometry()
        self.idle_state = IDLE_MODES[idle_mode]
        self.ramp = AccelerationRamp(limits)
        self.commands = 0
        self._lock = threading.Lock()
        self._sides = (SideCommand(0, NEVER), SideCommand(0, NEVER))
        self._velocity: Tuple[float, float] = (0.0, 0.0)   # cmd_vel after the limits
        self._velocity_stamp = NEVER
        self._source = SOURCE_NONE
        self._stamp: Optional[float] = None
        self._enabled = True
        self._enabled_since = NEVER
        self._held = False
        self._stop = protocol.stop_frame(front_bumper, rear_bumper)
        self._idle = self._encode(0, 0, self.idle_state)
        self._free = self._encode(0, 0, protocol.MOTOR_FREE)

    def clamp(self, rpm: int) -> int:
        """Clamp one side's requested RPM to +-max_rpm."""
        return max(-self.max_rpm, min(self.max_rpm, int(rpm)))

    # --- commands in ---------------------------------------------------------------------
    def set_wheel_rpm(self, left: Optional[int], right: Optional[int], stamp: float) -> bool:
        """Store a per-side motor RPM command received at ``stamp``; None leaves that
        side as it was. False (ignored) while the motors are disabled."""
        with self._lock:
            if not self._enabled:
                return False
            sides = list(self._sides)
            if self._source != SOURCE_CTRLCMD:
                # Switching from cmd_vel: the side not named starts from 0, not from an
                # RPM that cmd_vel never asked for.
                sides = [SideCommand(0, NEVER), SideCommand(0, NEVER)]
            for i, rpm in enumerate((left, right)):
                if rpm is not None:
                    sides[i] = SideCommand(self.clamp(rpm), stamp)
            self._sides = (sides[0], sides[1])
            self._accept(SOURCE_CTRLCMD, stamp)
        return True

    def set_body_velocity(self, v: float, w: float, stamp: float,
                          source: str = SOURCE_CMD_VEL) -> bool:
        """Store a body velocity command (m/s, rad/s) from ``source`` (cmd_vel, or wheel
        velocities turned into one). False (ignored) if it is not finite or the motors
        are disabled."""
        if not (math.isfinite(v) and math.isfinite(w)):
            return False
        with self._lock:
            if not self._enabled:
                return False
            self._velocity = kinematics.limit_velocity(v, w, self.ramp.limits)
            self._velocity_stamp = stamp
            self._accept(source, stamp)
        return True

    def _accept(self, source: str, stamp: float) -> None:
        self._source = source
        self._stamp = stamp
        self.commands += 1

    def set_enabled(self, enabled: bool, stamp: float) -> None:
        """Disabled: both sides Free (coast) and every command ignored. Enabled again:
        the sides stay at 0 until a command newer than ``stamp`` arrives."""
        with self._lock:
            if enabled and not self._enabled:
                self._enabled_since = stamp
            self._enabled = enabled

    def set_held(self, held: bool) -> None:
        """Held (a managed node not active): braked stop frames, whatever idle_mode and
        the motors switch, and the stored command forgotten, so that nothing from before
        drives when it is released."""
        with self._lock:
            self._held = held
            self._sides = (SideCommand(0, NEVER), SideCommand(0, NEVER))
            self._velocity, self._velocity_stamp = (0.0, 0.0), NEVER
            self._source, self._stamp = SOURCE_NONE, None

    def set_limits(self, max_rpm: int, cmd_timeout: float, limits: kinematics.Limits) -> None:
        """New RPM limit, command timeout and cmd_vel limits, from the next frame on (a
        run-time parameter change); a command already stored is limited again."""
        with self._lock:
            self.max_rpm = min(abs(int(max_rpm)), protocol.RPM_MAX)
            self.cmd_timeout = cmd_timeout
            self.ramp.limits = limits
            left, right = self._sides
            self._sides = (SideCommand(self.clamp(left.rpm), left.stamp),
                           SideCommand(self.clamp(right.rpm), right.stamp))
            self._velocity = kinematics.limit_velocity(*self._velocity, limits)

    # --- state -------------------------------------------------------------------------
    @property
    def enabled(self) -> bool:
        return self._enabled

    @property
    def held(self) -> bool:
        return self._held

    @property
    def source(self) -> str:
        """Which topic drives: CtrlCmd, cmd_vel, joint_commands or none."""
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
        out = self.ramp.next_step()
        if self.cmd_timeout > 0 and stamp is not None and stamp + self.cmd_timeout > now:
            expiry = stamp + self.cmd_timeout
            out = expiry if out is None else min(out, expiry)
        return out

    # --- frame out ---------------------------------------------------------------------
    def sides(self, now: float, connected_since: Optional[float]) -> Tuple[int, int]:
        """The RPM per side as commanded (before the direction arguments) at ``now``.

        Advances the acceleration ramp of a cmd_vel command: call it once per frame sent.
        """
        since = float("inf") if connected_since is None else connected_since
        since = max(since, self._enabled_since)
        with self._lock:
            live = self._enabled and self._stamp is not None and not self.timed_out(now)
            if live and self._source in VELOCITY_SOURCES and self._velocity_stamp >= since:
                v, w = self.ramp.step(self._velocity, now, self._velocity_stamp)
                left, right = kinematics.saturate(*self.geometry.rpm_for(v, w), self.max_rpm)
                return int(round(left)), int(round(right))
            left = right = 0
            if live and self._source == SOURCE_CTRLCMD:
                left, right = (s.rpm if s.stamp >= since else 0 for s in self._sides)
            self.ramp.hold(self.geometry.twist_for(left, right), now)
        return left, right

    def frame(self, now: float, connected_since: Optional[float]) -> bytes:
        """The control frame to send at ``now``."""
        if self._held:
            return self._stop
        if not self._enabled:
            return self._free
        left, right = self.sides(now, connected_since)
        if left == 0 and right == 0:
            return self._idle
        return self._encode(left * self.dirs[0], right * self.dirs[1], self.idle_state)

    def _encode(self, left: int, right: int, idle: int) -> bytes:
        return protocol.encode_command(left, right,
                                       left_state=protocol.motor_state_for(left, idle),
                                       right_state=protocol.motor_state_for(right, idle),
                                       **self.bumpers)

    def stop_frame(self) -> bytes:
        """Both sides braked at 0 RPM: what the node sends on exit, whatever idle_mode."""
        return self._stop
