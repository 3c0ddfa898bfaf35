"""Commands into the core and the warnings both nodes log, without ROS."""
from __future__ import annotations

import math
from typing import List

from mctrl_node.common import intake
from mctrl_node.common.driver import make_drive
from mctrl_node.core.keepalive import KeepaliveWriter
from mctrl_node.core.settings import make_settings


def make(frames: List[bytes], **params: float) -> intake.Intake:
    s = make_settings(params, {})
    drive = make_drive(s)
    def write(frame: bytes) -> bool:
        frames.append(frame)
        return True
    writer = KeepaliveWriter(drive, write, lambda: 0.0)
    return intake.Intake(drive, writer)


def test_a_command_goes_out_at_once_and_warns_of_what_it_ignores() -> None:
    frames: List[bytes] = []
    it = make(frames)
    warnings = it.ctrlcmd([(100, 5000), (101, 10), (104, 1)], now=1.0)
    assert {k for k, _ in warnings} == {"address", "clamp"}
    assert len(frames) == 1                                  # poked: written at once
    assert it.drive.sides(1.0, 0.0) == (3500, 10)
    assert it.cmd_vel(math.nan, 0.0, 1.1) and it.drive.sides(1.1, 0.0) == (3500, 10)
    assert it.set_enabled(False, 1.2).startswith("motors disabled")
    assert [k for k, _ in it.ctrlcmd([(100, 1), (101, 1)], 1.3)] == ["motors_disabled"]


def test_joint_commands_drive_each_side_at_its_motor_rpm() -> None:
    frames: List[bytes] = []
    it = make(frames, max_linear_acceleration=0.0, max_angular_acceleration=0.0)
    names = make_settings({}, {}).joint_names
    rad_s = 3.0                                    # 0.39 m/s at the wheel: within limits
    want = round(rad_s * it.drive.geometry.gear_ratio * 60 / (2 * math.pi))
    assert it.joint_commands(names, [rad_s, -rad_s, rad_s, -rad_s], names, 1.0) == []
    assert len(frames) == 1                        # poked: written at once
    assert it.drive.source == "joint_commands"
    assert it.drive.sides(1.01, 0.0) == (want, -want)
    assert it.drive.sides(1.6, 0.0) == (0, 0)      # cmd_timeout 0.5 s, as every command


def test_joint_commands_keep_cmd_vel_s_limits_nan_and_motors_switch() -> None:
    s = make_settings({}, {})
    it = make([])
    it.joint_commands(s.joint_names, [100.0] * 4, s.joint_names, 1.0)   # 13 m/s asked
    for t in (1.1, 1.2, 1.3, 1.4):                 # the acceleration ramp holds it
        v, _ = it.drive.geometry.twist_for(*it.drive.sides(t, 0.0))
        assert v <= s.max_linear_acceleration * (t - 1.0) + 0.01
    it = make([], max_linear_acceleration=0.0)
    it.joint_commands(s.joint_names, [100.0] * 4, s.joint_names, 1.0)
    v, _ = it.drive.geometry.twist_for(*it.drive.sides(1.1, 0.0))
    assert abs(v - s.max_linear_velocity) < 0.01   # the velocity limit holds it
    assert [k for k, _ in it.joint_commands(s.joint_names, [math.nan] * 4, s.joint_names,
                                            1.2)] == ["nonfinite"]
    huge = it.joint_commands(s.joint_names, [1e308] * 4, s.joint_names, 1.25)  # inf m/s
    assert [k for k, _ in huge] == ["not_finite"] and "joint_commands" in huge[0][1]
    it.set_enabled(False, 1.3)
    assert [k for k, _ in it.joint_commands(s.joint_names, [1.0] * 4, s.joint_names,
                                            1.4)] == ["motors_disabled"]


def test_every_refusal_of_the_gate_is_a_warning_on_every_command_path() -> None:
    from mctrl_node.core import motion
    names = make_settings({}, {}).joint_names
    for reason in motion.REFUSALS:
        it = make([], max_linear_acceleration=0.0)
        it.drive.gate.held = reason == motion.INACTIVE
        it.drive.gate.enabled = reason != motion.MOTORS_DISABLED
        it.drive.gate.stalled = reason == motion.STALLED
        it.drive.gate.fault = "reader: ValueError: x" if reason == motion.INTERNAL_FAULT else ""
        assert it.drive.gate.refusal() == reason
        for said in (it.ctrlcmd([(100, 500), (101, 500)], 1.0), it.cmd_vel(0.3, 0.0, 1.0),
                     it.joint_commands(names, [1.0] * 4, names, 1.0)):
            assert [k for k, _ in said] == [reason], (reason, said)
            assert "~" not in said[0][1] or "~clear_fault" in said[0][1] or \
                "~set_motors_enabled" in said[0][1]
