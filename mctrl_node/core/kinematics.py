"""Skid-steer kinematics of the chassis: body velocity <-> motor RPM, and the limits.

No ROS here. Motor RPM -> gearbox -> wheel of ``wheel_diameter`` (docs/protocol.md
section 6); the two sides ``wheel_separation * wheel_separation_multiplier`` apart (the
multiplier corrects for skid-steer slip in turns); each side's wheels of radius
``wheel_diameter / 2`` times its radius multiplier (diff_drive_controller's
``left_wheel_radius_multiplier`` and ``right_wheel_radius_multiplier``: UMBmark's
left/right diameter correction). Pairs here are physical (left, right); ``wired`` turns
them into the addresses' order (100, 101).
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence, Tuple, TypeVar

from . import chassis

T = TypeVar("T")


class Geometry(NamedTuple):
    """The chassis dimensions the conversions need (m, motor turns per wheel turn, mm)."""

    wheel_diameter: float = chassis.WHEEL_DIAMETER
    gear_ratio: float = chassis.GEAR_RATIO
    wheel_separation: float = chassis.WHEEL_SEPARATION
    wheel_separation_multiplier: float = chassis.WHEEL_SEPARATION_MULTIPLIER
    mm_per_count: float = chassis.MM_PER_COUNT
    left_radius_multiplier: float = 1.0
    right_radius_multiplier: float = 1.0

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
        return ((v - half) * k / self.left_radius_multiplier,
                (v + half) * k / self.right_radius_multiplier)

    def twist_for(self, left_rpm: float, right_rpm: float) -> Tuple[float, float]:
        """Inverse of rpm_for."""
        k = self.m_per_motor_rev / 60.0
        vl = left_rpm * k * self.left_radius_multiplier
        vr = right_rpm * k * self.right_radius_multiplier
        return (vl + vr) / 2.0, (vr - vl) / self.track

    def wheel_speed(self, rpm: float) -> float:
        """The fastest wheel's surface speed in m/s at a motor speed."""
        scale = max(self.left_radius_multiplier, self.right_radius_multiplier)
        return rpm * self.m_per_motor_rev / 60.0 * scale


def wrap(angle: float) -> float:
    """``angle`` in (-pi, pi], rad."""
    return math.atan2(math.sin(angle), math.cos(angle))


def side_travel(wheels: Sequence[float], geo: Geometry) -> Tuple[float, float]:
    """Each side's travel (left, right, m) from its wheels' (LF RF LB RB, m): the mean
    of its front and back wheel, times its radius multiplier."""
    return ((wheels[0] + wheels[2]) / 2.0 * geo.left_radius_multiplier,
            (wheels[1] + wheels[3]) / 2.0 * geo.right_radius_multiplier)


def midpoint_step(x: float, y: float, th: float, dl: float, dr: float,
                  track: float) -> Tuple[float, float, float, float, float, float]:
    """One step of dead reckoning: the sides travel ``dl`` and ``dr`` (m) from pose
    (x, y, th), the body along the heading at the step's middle. The pose after it (its
    heading not wrapped), the travel ``ds``, the turn ``dth`` and that middle heading."""
    ds = (dl + dr) / 2.0
    dth = (dr - dl) / track
    mid = th + dth / 2.0
    return x + ds * math.cos(mid), y + ds * math.sin(mid), th + dth, ds, dth, mid


def gear_ratio_from(counts_per_rev: float, wheel_diameter: float,
                    mm_per_count: float) -> float:
    """The gear ratio that counts per motor turn imply (``counts_per_motor_rev``'s
    inverse), given the wheel and the encoder scale."""
    return math.pi * wheel_diameter * 1000.0 / (mm_per_count * counts_per_rev)


def wired(pair: Tuple[T, T], swap_sides: bool) -> Tuple[T, T]:
    """Physical (left, right) as the addresses' (100, 101), and back: the same swap both
    ways, when address 100 drives the right side."""
    return (pair[1], pair[0]) if swap_sides else pair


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
