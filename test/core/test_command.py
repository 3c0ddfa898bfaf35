"""Drive: which frame a command means at a moment, without ROS, a port or a thread."""
from __future__ import annotations

import math
from typing import Tuple

import pytest

from mctrl_node.core import kinematics, motion
from mctrl_node.core import protocol as p
from mctrl_node.core.command import Drive
from mctrl_node.core.ramp import RAMP_STEP, AccelerationRamp


def sides(frame: bytes) -> Tuple[int, int]:
    c = p.decode_command(frame)
    return c.left_rpm, c.right_rpm


def test_stop_until_a_command_arrives() -> None:
    d = Drive()
    assert d.frame(10.0, connected_since=0.0) == p.stop_frame()


def test_command_directions_and_clamp() -> None:
    d = Drive(left_dir=-1, right_dir=1, max_rpm=1000)
    d.set_wheel_rpm(500, 5000, stamp=1.0)
    assert sides(d.frame(1.1, 0.0)) == (-500, 1000)


def test_one_side_message_changes_only_that_side() -> None:
    d = Drive()
    d.set_wheel_rpm(100, 200, stamp=1.0)
    d.set_wheel_rpm(None, -50, stamp=1.1)
    assert sides(d.frame(1.2, 0.0)) == (100, -50)


def test_timeout_stops_both_sides_and_zero_disables_it() -> None:
    d = Drive(cmd_timeout=0.5)
    d.set_wheel_rpm(100, 100, stamp=1.0)
    assert sides(d.frame(1.49, 0.0)) == (100, 100)
    assert d.deadline(1.2) == 1.5
    assert d.frame(1.5, 0.0) == p.stop_frame()
    assert d.timed_out(1.6) and d.deadline(1.6) is None
    d0 = Drive(cmd_timeout=0.0)
    d0.set_wheel_rpm(100, 100, stamp=1.0)
    assert sides(d0.frame(1000.0, 0.0)) == (100, 100)
    assert d0.deadline(1.0) is None


def test_stale_command_never_restarts_wheels_after_reconnect() -> None:
    d = Drive(cmd_timeout=0.0)
    d.set_wheel_rpm(300, 300, stamp=1.0)
    assert d.frame(2.0, connected_since=5.0) == p.stop_frame()   # command older than link
    d.set_wheel_rpm(None, 40, stamp=6.0)                                 # fresh, right side only
    assert sides(d.frame(6.1, connected_since=5.0)) == (0, 40)    # stale left stays 0
    assert d.frame(6.1, connected_since=None) == p.stop_frame()   # not connected


def test_bumper_bits_follow_settings() -> None:
    d = Drive(front_bumper=False, rear_bumper=True)
    d.set_wheel_rpm(10, 10, stamp=0.0)
    c = p.decode_command(d.frame(0.1, 0.0))
    assert not c.front_bumper_enabled and c.rear_bumper_enabled
    assert not p.decode_command(d.stop_frame()).front_bumper_enabled


def test_cmd_vel_ramps_within_the_acceleration_limit() -> None:
    limits = kinematics.Limits(max_linear_acceleration=1.0)
    d = Drive(limits=limits, cmd_timeout=0.0)
    d.set_body_velocity(0.5, 0.0, stamp=1.0)
    geo = d.geometry
    v_seen = [geo.twist_for(*sides(d.frame(1.0 + k * RAMP_STEP, 0.0)))[0] for k in range(1, 40)]
    steps = [b - a for a, b in zip(v_seen, v_seen[1:])]
    assert max(steps) <= 1.0 * RAMP_STEP * 1.05 + 1e-3   # whole RPM rounding
    assert v_seen[-1] == pytest.approx(0.5, abs=1e-3)
    assert d.deadline(1.0 + 40 * RAMP_STEP) is None       # reached: no more ramp frames


def test_the_ramp_starts_when_its_command_arrived() -> None:
    ramp = AccelerationRamp(kinematics.Limits(max_linear_acceleration=2.0))
    ramp.hold((0.0, 0.0), now=0.0)
    v, _ = ramp.step((1.0, 0.0), now=1.1, commanded_at=1.0)
    assert v == pytest.approx(0.2)         # 0.1 s since the command, not 1.1 s since the hold
    assert ramp.active and ramp.next_step() == pytest.approx(1.1 + RAMP_STEP)
    ramp.hold((0.0, 0.0), now=2.0)
    assert not ramp.active and ramp.next_step() is None


def test_held_sends_braked_stops_and_forgets_the_command() -> None:
    d = Drive(idle_mode="free")
    d.set_wheel_rpm(300, 300, stamp=1.0)
    d.set_held(True)
    assert d.frame(1.1, 0.0) == d.stop_frame() == p.stop_frame()   # braked, not free
    assert d.set_wheel_rpm(10, 10, 1.12) == motion.INACTIVE == d.gate.refusal()
    d.set_enabled(False, 1.15)
    assert d.frame(1.2, 0.0) == p.stop_frame()                     # held wins over coast
    assert d.set_body_velocity(0.1, 0.0, 1.18) == motion.INACTIVE  # the first reason
    d.set_enabled(True, 1.2)
    d.set_held(False)
    assert sides(d.frame(1.3, 0.0)) == (0, 0)                      # the 300 is gone
    assert d.set_body_velocity(math.nan, 0.0, 1.35) == motion.NOT_FINITE
    assert d.set_body_velocity(0.2, 0.0, 1.4, source="joint_commands") is None
    assert d.source == "joint_commands" and sides(d.frame(1.5, 0.0))[0] > 0


def test_swapped_sides_send_a_body_velocitys_left_rpm_to_address_101() -> None:
    geo = kinematics.Geometry()
    d = Drive(geometry=geo, swap_sides=True, left_dir=-1)
    d.set_body_velocity(0.0, 1.0, stamp=1.0)          # turn left: the left side backward
    left, right = geo.rpm_for(0.0, 1.0)
    a100, a101 = sides(d.frame(1.2, 0.0))
    assert (a100, a101) == (-round(right), round(left))  # 100 = right side, left_dir on 100


def test_swapped_sides_leave_ctrlcmd_on_the_raw_addresses() -> None:
    d = Drive(swap_sides=True)
    d.set_wheel_rpm(300, -200, stamp=1.0)
    assert sides(d.frame(1.1, 0.0)) == (300, -200)


def test_radius_multipliers_are_inverse_in_rpm_for_and_twist_for() -> None:
    geo = kinematics.Geometry(left_radius_multiplier=1.02, right_radius_multiplier=0.97)
    left, right = geo.rpm_for(0.5, 0.3)
    assert left < kinematics.Geometry().rpm_for(0.5, 0.3)[0]  # a bigger wheel turns slower
    assert geo.twist_for(left, right) == pytest.approx((0.5, 0.3))
