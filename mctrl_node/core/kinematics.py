"""Skid-steer kinematics of the chassis: body velocity <-> motor RPM, limits, odometry.

No ROS here. Geometry from PROTOCOL.md section 4: motor RPM -> gearbox -> wheel of
``wheel_diameter``; the two sides ``wheel_separation * wheel_separation_multiplier``
apart (the multiplier corrects for skid-steer slip in turns).
"""
from __future__ import annotations

import math
from typing import List, NamedTuple, Optional, Sequence, Tuple

from . import protocol


class Geometry(NamedTuple):
    wheel_diameter: float = 0.26          # m
    gear_ratio: float = 16.0              # motor turns per wheel turn
    wheel_separation: float = 0.5         # m, measure it on your robot
    wheel_separation_multiplier: float = 1.0
    mm_per_count: float = 1.0             # wheel travel per encoder count

    @property
    def track(self) -> float:
        """Effective distance between the sides, m."""
        return self.wheel_separation * self.wheel_separation_multiplier

    @property
    def m_per_motor_rev(self) -> float:
        return math.pi * self.wheel_diameter / self.gear_ratio

    def rpm_for(self, v: float, w: float) -> Tuple[float, float]:
        """Motor RPM per side (left, right) for forward speed v (m/s) and turn rate w (rad/s)."""
        half = w * self.track / 2.0
        k = 60.0 / self.m_per_motor_rev
        return (v - half) * k, (v + half) * k

    def twist_for(self, left_rpm: float, right_rpm: float) -> Tuple[float, float]:
        """Inverse of rpm_for."""
        k = self.m_per_motor_rev / 60.0
        vl, vr = left_rpm * k, right_rpm * k
        return (vl + vr) / 2.0, (vr - vl) / self.track

    def wheel_speed(self, rpm: float) -> float:
        """Wheel surface speed in m/s at a motor speed."""
        return rpm * self.m_per_motor_rev / 60.0


class Limits(NamedTuple):
    """Body velocity and acceleration limits; 0 or less means no limit."""

    max_linear_velocity: float = 0.0      # m/s
    max_angular_velocity: float = 0.0     # rad/s
    max_linear_acceleration: float = 0.0  # m/s^2
    max_angular_acceleration: float = 0.0  # rad/s^2


def limit_velocity(v: float, w: float, lim: Limits) -> Tuple[float, float]:
    """Scale (v, w) by one factor so both are within their limits: the arc is kept."""
    s = 1.0
    if lim.max_linear_velocity > 0 and abs(v) > lim.max_linear_velocity:
        s = min(s, lim.max_linear_velocity / abs(v))
    if lim.max_angular_velocity > 0 and abs(w) > lim.max_angular_velocity:
        s = min(s, lim.max_angular_velocity / abs(w))
    return v * s, w * s


def limit_acceleration(v0: float, w0: float, v1: float, w1: float, dt: float,
                       lim: Limits) -> Tuple[float, float]:
    """Step from (v0, w0) toward (v1, w1) in ``dt`` s within the acceleration limits.

    Both components advance by the same fraction of their change, so from rest the
    robot accelerates along the commanded arc.
    """
    dv, dw = v1 - v0, w1 - w0
    s = 1.0
    if lim.max_linear_acceleration > 0 and abs(dv) > lim.max_linear_acceleration * dt:
        s = min(s, lim.max_linear_acceleration * dt / abs(dv))
    if lim.max_angular_acceleration > 0 and abs(dw) > lim.max_angular_acceleration * dt:
        s = min(s, lim.max_angular_acceleration * dt / abs(dw))
    return v0 + dv * s, w0 + dw * s


def saturate(left: float, right: float, max_rpm: float) -> Tuple[float, float]:
    """Scale both sides by the same factor so neither exceeds ``max_rpm``."""
    peak = max(abs(left), abs(right))
    if peak <= max_rpm or peak == 0:
        return left, right
    s = max_rpm / peak
    return left * s, right * s


class OdomState(NamedTuple):
    x: float
    y: float
    theta: float
    v: float            # m/s, base frame
    w: float            # rad/s
    wheel_pos: Tuple[float, float, float, float]   # rad, LF RF LB RB
    wheel_vel: Tuple[float, float, float, float]   # rad/s


class Odometry:
    """Dead reckoning from the four encoder counts of each feedback frame.

    A count's delta is the difference modulo 2^32 read as int32, so the wrap changes
    nothing. Each side's travel is the mean of its front and back wheel; the direction
    arguments are applied, so forward is forward. A delta implying more than twice the
    possible wheel speed is dropped (and counted), not integrated.
    """

    def __init__(self, geometry: Geometry, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: float = protocol.RPM_MAX) -> None:
        self.geo = geometry
        self.dirs = (left_dir, right_dir, left_dir, right_dir)
        self.max_wheel_speed = geometry.wheel_speed(max_rpm)
        self.dropped = 0
        self._last: Optional[Sequence[int]] = None
        self._last_t = 0.0
        self.reset()

    def reset(self) -> None:
        """Pose back to zero (wheel positions too); the next frame is the new origin."""
        self.x = self.y = self.theta = 0.0
        self.v = self.w = 0.0
        self.wheel_pos: List[float] = [0.0, 0.0, 0.0, 0.0]
        self.wheel_vel: List[float] = [0.0, 0.0, 0.0, 0.0]

    def update(self, counts: Sequence[int], t: float) -> Optional[OdomState]:
        """Integrate one frame's counts read at monotonic time ``t``; None for the first
        frame or a dropped one."""
        last, self._last = self._last, counts
        last_t, self._last_t = self._last_t, t
        if last is None:
            return None
        dt = t - last_t
        m = self.geo.mm_per_count / 1000.0
        d = [protocol.encoder_delta(c, p) * m * s for c, p, s in zip(counts, last, self.dirs)]
        limit = 2.0 * self.max_wheel_speed * max(dt, 1e-3) + 2.0 * m
        if any(abs(x) > limit for x in d):
            self.dropped += 1
            return None
        dl = (d[0] + d[2]) / 2.0
        dr = (d[1] + d[3]) / 2.0
        ds = (dl + dr) / 2.0
        dth = (dr - dl) / self.geo.track
        mid = self.theta + dth / 2.0
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self.theta = math.atan2(math.sin(self.theta + dth), math.cos(self.theta + dth))
        radius = self.geo.wheel_diameter / 2.0
        for i in range(4):
            self.wheel_pos[i] += d[i] / radius
            self.wheel_vel[i] = d[i] / radius / dt if dt > 0 else 0.0
        if dt > 0:
            self.v, self.w = ds / dt, dth / dt
        return self.state()

    def state(self) -> OdomState:
        return OdomState(self.x, self.y, self.theta, self.v, self.w,
                         tuple(self.wheel_pos), tuple(self.wheel_vel))  # type: ignore[arg-type]
