"""The parameter table: positional arguments, checks, defaults from the chassis facts."""
from __future__ import annotations

import pytest

from mctrl_node.core import chassis, kinematics
from mctrl_node.core import settings as n


def test_positional_arguments_win_over_parameters() -> None:
    params = {"port": "/dev/ttyACM0", "baud": 9600, "left_dir": -1, "rate": 20.0, "typo": 1}
    s = n.make_settings(params, n.positional(["MCtrlNode", "/dev/ttyUSB3"]))
    assert (s.port, s.baud, s.left_dir, s.rate) == ("/dev/ttyUSB3", 9600, -1, 20.0)


@pytest.mark.parametrize("params", [
    {"rate": 0}, {"rate": "fast"}, {"cmd_timeout": -1}, {"front_bumper": "maybe"},
    {"baud": "x"}, {"left_dir": 2}, {"right_dir": True}, {"feedback_length_bytes": [300]},
    {"max_rpm": "lots"},
])
def test_bad_parameters_are_usage_errors(params) -> None:
    with pytest.raises(n.UsageError):
        n.make_settings(params, {})


def test_chassis_defaults_are_stated_once() -> None:
    s, g = n.Settings(), kinematics.Geometry()
    assert (s.wheel_diameter, s.gear_ratio, s.wheel_separation, s.mm_per_count) == \
        (g.wheel_diameter, g.gear_ratio, g.wheel_separation, g.mm_per_count) == \
        (chassis.WHEEL_DIAMETER, chassis.GEAR_RATIO, chassis.WHEEL_SEPARATION,
         chassis.MM_PER_COUNT)
    assert s.rate == chassis.KEEPALIVE_RATE
