"""The emulated firmware and its fault switches, without a pty."""
from __future__ import annotations

import math
from typing import Any

import pytest

from mctrl_node.core import chassis
from mctrl_node.core import protocol as p
from mctrl_node.sim import faults as f
from mctrl_node.sim.firmware import ACCEL_RPM_S, COAST_RPM_S, Firmware


def run_cmd(left: int, right: int, **kw: Any) -> p.Command:
    return p.decode_command(p.encode_command(left, right, **kw))


def test_coast_is_slower_than_brake() -> None:
    fw = Firmware()
    fw.receive(run_cmd(0, 0, left_state=p.MOTOR_FREE), 0.0)
    fw.rpm = [1000.0, 1000.0]
    fw.advance(0.1)
    assert fw.rpm[0] == 1000.0 - COAST_RPM_S * 0.1
    assert fw.rpm[1] == 1000.0 - ACCEL_RPM_S * 0.1
    assert fw.pose.theta < 0    # the coasting left side runs on: the chassis turns right


def test_wheels_travel_by_the_chassis_facts() -> None:
    fw = Firmware()
    fw.rpm = [1600.0, 1600.0]
    fw.receive(run_cmd(1600, 1600), 0.0)
    fw.advance(0.4)     # within the watchdog: full speed throughout
    mm = 1600 / chassis.GEAR_RATIO / 60.0 * math.pi * chassis.WHEEL_DIAMETER * 1000 * 0.4
    assert fw.encoders == tuple(round(mm) for _ in range(4))
    assert fw.pose.x == pytest.approx(mm / 1000.0)


def test_watchdog_drops_the_command() -> None:
    fw = Firmware()
    fw.receive(run_cmd(500, 500), 0.0)
    fw.advance(chassis.CONTROLLER_WATCHDOG - 0.01)
    assert fw.command is not None and fw.watchdog_trips == 0
    fw.advance(chassis.CONTROLLER_WATCHDOG + 0.01)
    assert fw.command is None and fw.watchdog_trips == 1


def test_reported_fields_reach_the_frame_and_typos_are_refused() -> None:
    fw = Firmware()
    fw.set_reported(soc=42, temperature=-5, obstacle=p.OBST_REAR)
    fw.set_rc(True)
    fb = p.decode_feedback(p.encode_feedback(fw.feedback()))
    assert (fb.soc, fb.temperature, fb.rear_bumper, fb.rc_active) == (42, -5, True, True)
    fw.set_rc(False)
    assert not fw.feedback().rc_active
    with pytest.raises(AttributeError):
        fw.set_reported(battery=3)


def test_faults_spoil_split_and_pass_frames() -> None:
    good = p.encode_feedback(p.make_feedback())
    sw = f.Faults()
    assert sw.shape(good) == [good]
    sw.corrupt_next(1, "checksum")
    sw.corrupt_next(1, "length")
    sw.split_next(1)
    bad_sum = sw.shape(good)
    assert b"".join(bad_sum) != good and len(bad_sum) == 3
    with pytest.raises(ValueError):
        p.decode_feedback(b"".join(bad_sum))
    [bad_len] = sw.shape(good)
    assert bad_len[2] == f.BAD_LENGTH_BYTE and p.checksum(bad_len[:-1]) == bad_len[-1]
    assert sw.shape(good) == [good]
    with pytest.raises(ValueError):
        sw.corrupt_next(1, "noise")
