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
