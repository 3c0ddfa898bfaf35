"""The latest command from either source, and the control frame it means at a moment.

No ROS here, and every time is ``time.monotonic()`` (passed in), so a jump of the wall
clock changes nothing. ``Drive`` stores commands; ``keepalive.KeepaliveWriter`` asks it
for the frame to send.
"""
from __future__ import annotations

import math
import threading
from typing import NamedTuple, Optional, Tuple

from . import kinematics, motion, protocol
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


class Frames:
    """The control frames' bytes: the direction arguments, bumper enables and idle state
    applied; the constant ones made once."""

    def __init__(self, dirs: Tuple[int, int], idle_state: int, front_bumper: bool,
                 rear_bumper: bool) -> None:
        self.dirs = dirs
        self.idle_state = idle_state
        self.bumpers = {"front_bumper": front_bumper, "rear_bumper": rear_bumper}
        #: Both sides braked at 0 RPM: exit, a held or stalled drive, whatever idle_mode.
        self.stop = protocol.stop_frame(front_bumper, rear_bumper)
        self.free = self._encode(0, 0, protocol.MOTOR_FREE)
        self.idle = self._encode(0, 0, idle_state)

    def sides(self, left: int, right: int) -> bytes:
        """Addresses 100 and 101 at these RPM (before the direction arguments)."""
        if left == 0 and right == 0:
            return self.idle
        return self._encode(left * self.dirs[0], right * self.dirs[1], self.idle_state)

    def _encode(self, left: int, right: int, idle: int) -> bytes:
        return protocol.encode_command(left, right,
                                       left_state=protocol.motor_state_for(left, idle),
                                       right_state=protocol.motor_state_for(right, idle),
                                       **self.bumpers)


class Drive:
    """Holds the latest command from either source and turns it into a control frame.

    Sources: per-side motor RPM (``set_wheel_rpm``, from /CtrlCmd) and body velocity
    (``set_body_velocity``, from cmd_vel); the most recent valid command drives. A side
    set before the current connection started (or before the motors were enabled)
    counts as 0, so a stale command never restarts the wheels. When ``cmd_timeout`` > 0
    and no command came for that long, both sides go to 0 RPM at once. A side at 0 RPM
    is in ``idle_mode`` (brake = Stop, free = coast). ``swap_sides``: address 100
    drives the right side, so a body velocity's left RPM goes to 101; a /CtrlCmd stays
    the vendor's raw addresses, and the direction arguments are the addresses'.
    Whether a command is obeyed is the ``gate``'s to say; a stall (``stall()``) brakes
    both sides and forgets the command until a zero one, the timeout or ``clear_stall``.
    """

    def __init__(self, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: int = protocol.RPM_MAX, cmd_timeout: float = 0.5,
                 front_bumper: bool = True, rear_bumper: bool = True,
                 geometry: Optional[kinematics.Geometry] = None,
                 limits: kinematics.Limits = kinematics.Limits(),
                 idle_mode: str = "brake", swap_sides: bool = False) -> None:
        if idle_mode not in IDLE_MODES:
            raise ValueError("idle_mode must be one of {}".format(sorted(IDLE_MODES)))
        self.swap_sides = swap_sides
        self.max_rpm = min(abs(int(max_rpm)), protocol.RPM_MAX)
        self.cmd_timeout = cmd_timeout
        self.geometry = geometry or kinematics.Geometry()
        self.frames = Frames((left_dir, right_dir), IDLE_MODES[idle_mode], front_bumper,
                             rear_bumper)
        #: Addresses 100 and 101's RPM in the last frame made (0, 0 for a stop or coast).
        self.last_sides: Tuple[int, int] = (0, 0)
        self.ramp = AccelerationRamp(limits)
        self.commands = 0
        self._lock = threading.Lock()
        self._sides = (SideCommand(0, NEVER), SideCommand(0, NEVER))
        self._velocity: Tuple[float, float] = (0.0, 0.0)   # cmd_vel after the limits
        self._velocity_stamp = NEVER
        self._source = SOURCE_NONE
        self._stamp: Optional[float] = None
        #: Whether commands are obeyed (``motion.Gate``: held, enabled, stalled).
        self.gate = motion.Gate()
        self._enabled_since = NEVER

    def clamp(self, rpm: int) -> int:
        """Clamp one side's requested RPM to +-max_rpm."""
        return max(-self.max_rpm, min(self.max_rpm, int(rpm)))

    # --- commands in ---------------------------------------------------------------------
    def set_wheel_rpm(self, left: Optional[int], right: Optional[int],
                      stamp: float) -> Optional[str]:
        """Store a per-side motor RPM command received at ``stamp``; None leaves that
        side as it was. Returns None when stored, else why not (``gate.refusal()``)."""
        with self._lock:
            refused = self.gate.command(not left and not right, stamp)
            if refused:
                return refused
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
        return None

    def set_body_velocity(self, v: float, w: float, stamp: float,
                          source: str = SOURCE_CMD_VEL) -> Optional[str]:
        """Store a body velocity command (m/s, rad/s) from ``source`` (cmd_vel, or wheel
        velocities turned into one). Returns None when stored, else why not:
        ``motion.NOT_FINITE`` or the gate's refusal."""
        if not (math.isfinite(v) and math.isfinite(w)):
            return motion.NOT_FINITE
        with self._lock:
            refused = self.gate.command(v == 0.0 and w == 0.0, stamp)
            if refused:
                return refused
            self._velocity = kinematics.limit_velocity(v, w, self.ramp.limits)
            self._velocity_stamp = stamp
            self._accept(source, stamp)
        return None

    def _accept(self, source: str, stamp: float) -> None:
        self._source = source
        self._stamp = stamp
        self.commands += 1

    def set_enabled(self, enabled: bool, stamp: float) -> None:
        """Disabled: both sides Free (coast) and every command ignored. Enabled again:
        the sides stay at 0 until a command newer than ``stamp`` arrives."""
        with self._lock:
            if enabled and not self.gate.enabled:
                self._enabled_since = stamp
            self.gate.enabled = enabled

    def set_held(self, held: bool) -> None:
        """Held (a managed node not active): braked stop frames, whatever idle_mode and
        the motors switch, and the stored command forgotten, so that nothing from before
        drives when it is released."""
        with self._lock:
            self.gate.held = held
            self._forget()

    def stall(self) -> None:
        """A side did not follow its command (``stall.StallRule``): braked stop frames and
        the command forgotten, commands refused until a zero one, the command timeout
        or ``clear_stall``."""
        with self._lock:
            self.gate.stalled = True
            self._forget()

    def clear_stall(self) -> bool:
        """~clear_fault: commands obeyed again at once. True if there was a stall."""
        with self._lock:
            was, self.gate.stalled = self.gate.stalled, False
        return was

    def _forget(self) -> None:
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
        """The RPM of addresses 100 and 101 as commanded (before the direction arguments)
        at ``now``.

        Advances the acceleration ramp of a cmd_vel command: call it once per frame sent.
        """
        since = float("inf") if connected_since is None else connected_since
        since = max(since, self._enabled_since)
        with self._lock:
            live = self.gate.enabled and self._stamp is not None and not self.timed_out(now)
            if live and self._source in VELOCITY_SOURCES and self._velocity_stamp >= since:
                v, w = self.ramp.step(self._velocity, now, self._velocity_stamp)
                left, right = kinematics.saturate(*self.geometry.rpm_for(v, w), self.max_rpm)
                return kinematics.wired((int(round(left)), int(round(right))), self.swap_sides)
            left = right = 0
            if live and self._source == SOURCE_CTRLCMD:
                left, right = (s.rpm if s.stamp >= since else 0 for s in self._sides)
            self.ramp.hold(self.geometry.twist_for(
                *kinematics.wired((left, right), self.swap_sides)), now)
        return left, right

    def frame(self, now: float, connected_since: Optional[float]) -> bytes:
        """The control frame to send at ``now``."""
        gate = self.gate
        if gate.stalled and gate.quiet(now, self.cmd_timeout):
            gate.stalled = False          # the commands stopped: the timeout clears it
        if gate.held or gate.stalled or gate.fault:
            self.last_sides = (0, 0)
            return self.frames.stop
        if not gate.enabled:
            self.last_sides = (0, 0)
            return self.frames.free
        self.last_sides = self.sides(now, connected_since)
        return self.frames.sides(*self.last_sides)

    def stop_frame(self) -> bytes:
        """Both sides braked at 0 RPM: what the node sends on exit, whatever idle_mode."""
        return self.frames.stop
