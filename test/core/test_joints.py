"""Wheel joint velocity commands read into side velocities, without ROS."""
from __future__ import annotations

import math

from mctrl_node.core import chassis, joints
from mctrl_node.core.settings import Settings

NAMES = Settings().joint_names          # LF RF LB RB


def test_the_gearbox_turns_wheel_rad_s_into_motor_rpm() -> None:
    assert joints.motor_rpm(2 * math.pi, chassis.GEAR_RATIO) == chassis.GEAR_RATIO * 60.0
    assert math.isclose(joints.motor_rpm(-1.0, 20.0), -20.0 * 60.0 / (2 * math.pi))


def test_each_side_is_its_two_joints_in_any_order() -> None:
    # reversed: RB, LB, RF, LF
    got = joints.read(list(reversed(NAMES)), [2.0, 1.0, 2.0, 1.0], NAMES)
    assert got.sides == (1.0, 2.0) and got.warnings == [] and not got.rejected
    got = joints.read(list(reversed(NAMES)), [4.0, 3.0, 2.0, 1.0], NAMES)
    assert got.sides == (2.0, 3.0)                 # each side's mean, and a warning
    assert [k for k, _ in got.warnings] == ["disagree", "disagree"]


def test_sides_that_agree_within_the_tolerance_are_not_warned_of() -> None:
    d = joints.SIDE_TOLERANCE / 2
    got = joints.read(NAMES, [1.0, 2.0, 1.0 + d, 2.0 - d], NAMES)
    assert got.warnings == [] and math.isclose(got.sides[0], 1.0 + d / 2)


def test_one_joint_per_side_is_enough_and_unknown_ones_are_named() -> None:
    got = joints.read([NAMES[0], NAMES[3], "arm_joint"], [1.0, -1.0, 9.0], NAMES)
    assert got.sides == (1.0, -1.0) and not got.rejected
    assert [k for k, _ in got.warnings] == ["joints"] and "arm_joint" in got.warnings[0][1]


def test_what_cannot_be_obeyed_is_rejected_with_the_reason() -> None:
    for names, velocities, why in (
            (NAMES, [1.0, math.nan, 1.0, 1.0], "non-finite"),
            (NAMES, [1.0, math.inf, 1.0, 1.0], "non-finite"),
            (NAMES, [1.0, 1.0], "4 names but 2 velocities"),
            ([NAMES[0], NAMES[2]], [1.0, 1.0], "right wheels"),
            (["a", "b"], [1.0, 1.0], "left and right wheels")):
        got = joints.read(names, velocities, NAMES)
        assert got.rejected and why in got.warnings[-1][1], (names, got)
