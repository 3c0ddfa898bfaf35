"""The acceleration ramp of body-velocity commands.

No ROS. From the velocity last sent, each frame steps toward the target within the
linear and angular acceleration limits (both components by the same fraction, so the
robot accelerates along the commanded arc), one step every ``RAMP_STEP`` seconds.
"""
from __future__ import annotations

from typing import Optional, Tuple

from .kinematics import Limits, limit_acceleration

#: Frame interval while an acceleration limit ramps the speed, s.
RAMP_STEP = 0.02
#: The longest step: after a stall, the ramp does not jump by more than this, s.
MAX_STEP = 0.5

Twist = Tuple[float, float]


class AccelerationRamp:
    """The body velocity (v m/s, w rad/s) sent last, and its steps toward a target."""

    def __init__(self, limits: Limits) -> None:
        self.limits = limits
        self.velocity: Twist = (0.0, 0.0)
        self.active = False
        self._last: Optional[float] = None

    def hold(self, velocity: Twist, now: float) -> None:
        """Not ramping: ``velocity`` is what is sent at ``now``."""
        self.velocity = velocity
        self.active = False
        self._last = now

    def step(self, target: Twist, now: float, commanded_at: float) -> Twist:
        """The velocity to send at ``now`` toward ``target``, commanded at ``commanded_at``.

        A ramp under way continues from its last step; a new one starts when its command
        arrived, not at the keepalive frame before it.
        """
        start = self._last if self._last is not None else now
        if not self.active:
            start = max(start, commanded_at)
        dt = min(max(now - start, 0.0), MAX_STEP)
        self._last = now
        self.velocity = limit_acceleration(*self.velocity, *target, dt, self.limits)
        self.active = self.velocity != tuple(target)
        return self.velocity

    def next_step(self) -> Optional[float]:
        """When the next ramp frame is due, or None when not ramping."""
        if self.active and self._last is not None:
            return self._last + RAMP_STEP
        return None
