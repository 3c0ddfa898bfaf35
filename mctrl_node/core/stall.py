"""The stall rule: a wheel commanded to turn that does not. No ROS.

A side commanded at ``stall_rpm`` motor RPM or more, one of whose wheels turns at less
than ``STALL_FRACTION`` of that speed in the commanded direction (its encoder still, or
turning the other way) for ``stall_timeout`` seconds, is stalled: a blocked wheel, a
tripped motor driver, a broken coupling. Speeds are motor RPM, forward positive, of the
physical sides and wheels (the direction arguments and ``swap_sides`` applied), so a
reversal, an encoder's wrap and a reconnect are the odometry's to read, not ours.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, List, NamedTuple, Optional, Sequence, Tuple

from . import chassis, joints, kinematics

if TYPE_CHECKING:
    from .command import Drive
    from .odometry import Odometry

#: A wheel slower than this fraction of its side's command is not following it. Far below
#: any speed error a wrong gear ratio or encoder scale makes (16 for 20 is 0.8).
STALL_FRACTION = 0.25
#: A stop is dated from the last frame that saw the wheel follow, at most this long
#: before the frame that saw it stopped (two frames at 20 Hz): after a silence of the
#: feedback, what the wheel did in it is not known.
BACKDATE_MAX = 0.1
SIDES = chassis.SIDE_NAMES
SIDE_OF = chassis.SIDE_OF


class Stall(NamedTuple):
    """What stalled: the side, what it was commanded, what its wheels did."""

    side: str
    commanded: int                   # motor RPM
    measured: Tuple[float, float]    # motor RPM of the side's front and back wheel
    wheels: Tuple[str, ...]          # the wheels that did not follow
    seconds: float

    def sentence(self) -> str:
        """One line for the log: what, and what the encoders read."""
        front, back = (chassis.WHEELS[i] for i in chassis.WHEELS_OF[SIDES.index(self.side)])
        return ("the {} side was commanded {:+d} RPM and wheel(s) {} did not follow for "
                "{:.1f} s (encoders: {} {:+.0f}, {} {:+.0f} RPM)".format(
                    self.side, self.commanded, ", ".join(self.wheels), self.seconds, front,
                    self.measured[0], back, self.measured[1]))


class StallRule:
    """Watches each wheel against its side's command, frame by frame."""

    def __init__(self, stall_rpm: float, timeout: float,
                 fraction: float = STALL_FRACTION) -> None:
        self.stall_rpm = abs(stall_rpm)
        self.timeout = timeout
        self.fraction = fraction
        self._since: List[Optional[float]] = [None] * len(chassis.WHEELS)
        self._last_t: Optional[float] = None

    @property
    def enabled(self) -> bool:
        """``stall_timeout`` 0 turns the rule off."""
        return self.timeout > 0

    def reset(self) -> None:
        """Forget what was watched (a reconnect, a stop, a stall said)."""
        self._since = [None] * len(chassis.WHEELS)
        self._last_t = None

    def watches(self, commanded: Tuple[int, int]) -> bool:
        """Whether either side of the physical (left, right) command is fast enough to
        be watched."""
        return abs(commanded[0]) >= self.stall_rpm or abs(commanded[1]) >= self.stall_rpm

    def rest(self, t: float) -> None:
        """A frame at ``t`` with no side watched (``watches`` False): every wheel
        follows, at no cost of the wheels' speeds (most frames: standing, slow)."""
        if any(began is not None for began in self._since):
            self._since = [None] * len(chassis.WHEELS)
        self._last_t = t

    def update(self, t: float, commanded: Tuple[int, int],
               measured: Sequence[float]) -> Optional[Stall]:
        """One frame at ``t``: the physical (left, right) command and each wheel's motor
        RPM (LF RF LB RB). A ``Stall`` when a side has not followed for the timeout,
        counted from the last frame that saw the wheel follow (it stopped after it)."""
        if not self.enabled:
            return None
        if not self.watches(commanded):
            self.rest(t)
            return None
        seen_following = t if self._last_t is None else max(self._last_t, t - BACKDATE_MAX)
        self._last_t = t
        late: List[Tuple[int, float]] = []
        for i, rpm in enumerate(measured):
            cmd = commanded[SIDE_OF[i]]
            began = self._since[i]
            if abs(cmd) < self.stall_rpm or rpm * (1 if cmd > 0 else -1) >= \
                    self.fraction * abs(cmd):
                self._since[i] = None
            elif began is None:
                self._since[i] = seen_following
            elif t - began >= self.timeout:
                late.append((i, began))
        if not late:
            return None
        side = SIDE_OF[late[0][0]]
        wheels = tuple(chassis.WHEELS[i] for i, _ in late if SIDE_OF[i] == side)
        seconds = t - min(began for _, began in late)
        self.reset()
        front, back = chassis.WHEELS_OF[side]
        return Stall(SIDES[side], int(commanded[side]), (measured[front], measured[back]),
                     wheels, seconds)


class StallWatch:
    """The stall rule as the node and the panel run it: each frame, the physical sides'
    command (``swap_sides`` applied) against each wheel's speed from the odometry (the
    directions applied), and the drive stopped when a side stalls. ``sentence`` is the
    latest stall's, "" once the drive is no longer stalled."""

    def __init__(self, stall_rpm: float, stall_timeout: float) -> None:
        self.rule = StallRule(stall_rpm, stall_timeout)
        self._sentence = ""

    @property
    def enabled(self) -> bool:
        return self.rule.enabled

    def on_frame(self, t: float, drive: "Drive", odometry: "Odometry") -> Optional[Stall]:
        """The frame the odometry has just read, at ``t``: the new stall (the drive is
        stopped: send its stop frame), None when nothing new stalled."""
        if not self.rule.enabled:
            return None
        commanded = kinematics.wired(drive.last_sides, drive.swap_sides)
        if not self.rule.watches(commanded):
            self.rule.rest(t)
            return None
        gear = drive.geometry.gear_ratio
        measured = [joints.motor_rpm(v, gear) for v in odometry.wheel_rate]
        stall = self.rule.update(t, commanded, measured)
        if stall is None or drive.gate.stalled:
            return None
        drive.stall()
        self._sentence = stall.sentence()
        return stall

    def sentence(self, drive: "Drive") -> str:
        """What stalled, while ``drive`` is still stalled."""
        if not drive.gate.stalled:
            self._sentence = ""
        return self._sentence

    def reset(self) -> None:
        """Forget what was watched (a reconnect, a cleared stall)."""
        self.rule.reset()
