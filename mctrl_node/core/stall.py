"""The stall rule: a wheel commanded to turn that does not. No ROS.

A side commanded at ``stall_rpm`` motor RPM or more, one of whose wheels turns at less
than ``STALL_FRACTION`` of that speed in the commanded direction (its encoder still, or
turning the other way) for ``stall_timeout`` seconds, is stalled: a blocked wheel, a
tripped motor driver, a broken coupling. Speeds are motor RPM, forward positive, of the
physical sides and wheels (the direction arguments and ``swap_sides`` applied), so a
reversal, an encoder's wrap and a reconnect are the odometry's to read, not ours.
"""
from __future__ import annotations

from typing import List, NamedTuple, Optional, Sequence, Tuple

from . import chassis

#: A wheel slower than this fraction of its side's command is not following it. Far below
#: any speed error a wrong gear ratio or encoder scale makes (16 for 20 is 0.8).
STALL_FRACTION = 0.25
#: A stop is dated from the last frame that saw the wheel follow, at most this long
#: before the frame that saw it stopped (two frames at 20 Hz): after a silence of the
#: feedback, what the wheel did in it is not known.
BACKDATE_MAX = 0.1
SIDES = ("left", "right")
#: Each wheel's side (LF RF LB RB: left, right, left, right).
SIDE_OF = tuple(0 if name.startswith("L") else 1 for name in chassis.WHEELS)


class Stall(NamedTuple):
    """What stalled: the side, what it was commanded, what its wheels did."""

    side: str
    commanded: int                   # motor RPM
    measured: Tuple[float, float]    # motor RPM of the side's front and back wheel
    wheels: Tuple[str, ...]          # the wheels that did not follow
    seconds: float

    def sentence(self) -> str:
        """One line for the log: what, and what the encoders read."""
        k = SIDES.index(self.side)
        front, back = chassis.WHEELS[k], chassis.WHEELS[k + 2]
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

    def update(self, t: float, commanded: Tuple[int, int],
               measured: Sequence[float]) -> Optional[Stall]:
        """One frame at ``t``: the physical (left, right) command and each wheel's motor
        RPM (LF RF LB RB). A ``Stall`` when a side has not followed for the timeout,
        counted from the last frame that saw the wheel follow (it stopped after it)."""
        if not self.enabled:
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
        return Stall(SIDES[side], int(commanded[side]), (measured[side], measured[side + 2]),
                     wheels, seconds)
