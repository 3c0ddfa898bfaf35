"""The facts every tool reads the same way: the gear from counts, the wheels' sides."""
from __future__ import annotations

import pytest

from mctrl_node.core import chassis, kinematics


def test_the_gear_ratio_from_counts_per_motor_turn() -> None:
    # a 0.26 m wheel travels 816.81 mm a turn: 816.81 counts at 1 mm a count; a 16:1
    # gearbox makes that 51.05 counts a motor turn, at 0.5 mm a count 102.10
    assert kinematics.gear_ratio_from(51.0509, 0.26, 1.0) == pytest.approx(16.0, rel=1e-5)
    assert kinematics.gear_ratio_from(102.1018, 0.26, 0.5) == pytest.approx(16.0, rel=1e-5)
    assert kinematics.gear_ratio_from(40.8407, 0.26, 1.0) == pytest.approx(20.0, rel=1e-5)


def test_each_wheel_has_its_side_and_each_side_its_wheels() -> None:
    assert chassis.SIDE_OF == (0, 1, 0, 1)
    assert chassis.WHEELS_OF == ((0, 2), (1, 3))
    assert [chassis.WHEELS[i] for i in chassis.WHEELS_OF[0]] == ["LF", "LB"]


def test_wrap_keeps_an_angle_in_one_turn() -> None:
    import math
    assert kinematics.wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert kinematics.wrap(-7.0) == pytest.approx(-7.0 + 2 * math.pi)
    assert kinematics.wrap(0.25) == pytest.approx(0.25)


def test_side_travel_is_each_sides_mean_times_its_radius_multiplier() -> None:
    geo = kinematics.Geometry(left_radius_multiplier=1.1, right_radius_multiplier=0.9)
    assert kinematics.side_travel((1.0, 2.0, 3.0, 4.0), geo) == pytest.approx((2.2, 2.7))


def test_midpoint_steps_along_a_quarter_circle_end_on_it() -> None:
    """Many small steps of a left turn on a 1 m radius: the chord's end, not a drift."""
    import math
    track, n = 0.5, 1000
    arc = math.pi / 2 / n                              # rad per step
    dl, dr = (1.0 - track / 2) * arc, (1.0 + track / 2) * arc
    x = y = th = 0.0
    for _ in range(n):
        x, y, th, ds, dth, mid = kinematics.midpoint_step(x, y, th, dl, dr, track)
    assert (x, y, th) == pytest.approx((1.0, 1.0, math.pi / 2), abs=1e-6)
    assert ds == pytest.approx(arc) and dth == pytest.approx(arc)
    assert mid == pytest.approx(th - arc / 2)
