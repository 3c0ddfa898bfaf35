"""The emulated chassis' truth: each value changes what the firmware does, as a real
chassis that differs from the manual would, and a truth file reads as it says."""
from __future__ import annotations

import math

import pytest

from mctrl_node.core import chassis
from mctrl_node.core import protocol as p
from mctrl_node.sim.firmware import Firmware
from mctrl_node.sim.truth import Truth, TruthError, load_truth, make_truth


def run(fw: Firmware, left: int, right: int, seconds: float, step: float = 0.01) -> None:
    """Command (left, right) for ``seconds``, frames every ``step``."""
    t = fw._last_step or 0.0
    end = t + seconds
    while t < end:
        fw.receive(p.decode_command(p.encode_command(left, right)), t)
        t += step
    fw.advance(t)


def test_counts_follow_gear_and_scale_while_travel_follows_the_real_tyre() -> None:
    truth = Truth(gear_ratio=20.0, mm_per_count=(0.5,) * 4, left_wheel_diameter=0.2626)
    fw = Firmware(truth)
    run(fw, 300, 300, 2.0)
    cpr = math.pi * 260.0 / 20.0 / 0.5
    revs = fw.counts[1] / cpr                       # motor turns of the right side
    assert truth.counts_per_motor_rev(0) == pytest.approx(cpr)
    assert fw.counts[0] == pytest.approx(fw.counts[1])      # the counts do not see the tyre
    assert fw.pose.theta < 0                        # the bigger left wheel turns it right
    assert fw.pose.x == pytest.approx(revs / 20.0 * math.pi * (0.2626 + 0.26) / 2, rel=1e-3)


def test_skid_slows_the_yaw_not_the_counts() -> None:
    plain, skid = Firmware(Truth()), Firmware(Truth(skid=1.6))
    for fw in (plain, skid):
        run(fw, -300, 300, 1.0)
    assert skid.counts == plain.counts
    assert skid.pose.theta == pytest.approx(plain.pose.theta / 1.6)


def test_swapped_sides_and_an_inverted_motor_move_the_robot_not_the_counts() -> None:
    fw = Firmware(Truth(swap_sides=True, inverted_motors=(101,)))
    run(fw, 300, 0, 1.0)               # address 100 alone: the right side, forward
    assert fw.counts[0] > 0 and fw.counts[1] == 0 and fw.pose.theta > 0
    fw = Firmware(Truth(inverted_motors=(100,)))
    run(fw, 300, 300, 1.0)             # the left side runs backward: a spin to the left
    assert fw.counts[0] > 0 and abs(fw.pose.x) < 1e-9 and fw.pose.theta > 0


def test_inverted_encoder_and_blocked_wheel() -> None:
    fw = Firmware(Truth(inverted_encoders=("LB",), blocked_wheels=("RF",)))
    run(fw, 300, 300, 1.0)
    lf, rf, lb, rb = fw.counts
    assert lb == pytest.approx(-lf) and rf == 0 and rb > 0
    assert fw.pose.theta < 0           # the right side drags at half speed: it turns right


def test_deadband_top_speed_and_acceleration() -> None:
    fw = Firmware(Truth(deadband=40.0, top_rpm=250.0, accel=500.0))
    run(fw, 39, 39, 0.5)
    assert fw.rpm == [0.0, 0.0] and fw.counts == [0.0] * 4
    run(fw, 300, 41, 0.2)
    assert fw.rpm[0] == pytest.approx(100.0, abs=6.0)     # 500 RPM/s for 0.2 s
    run(fw, 300, 41, 1.0)
    assert fw.rpm == [250.0, 41.0]


def test_watchdog_of_the_truth() -> None:
    fw = Firmware(Truth(watchdog=0.3))
    fw.receive(p.decode_command(p.encode_command(500, 500)), 0.0)
    fw.advance(0.29)
    assert fw.command is not None
    fw.advance(0.31)
    assert fw.command is None and fw.watchdog_trips == 1


def test_truth_file_and_its_mistakes(tmp_path) -> None:
    path = tmp_path / "truth.yaml"
    path.write_text("gear_ratio: 20\nmm_per_count: 0.5\nswap_sides: true\n"
                    "inverted_encoders: LB\nlength_byte: 0x31\n")
    truth = load_truth(str(path))
    assert truth.gear_ratio == 20.0 and truth.mm_per_count == (0.5,) * 4
    assert truth.swap_sides and truth.inverted_encoders == ("LB",)
    assert truth.length_byte == 0x31 and truth.watchdog == chassis.CONTROLLER_WATCHDOG
    assert make_truth({"mm_per_count": [1, 1, 0.5, 1]}).mm_per_count == (1.0, 1.0, 0.5, 1.0)
    for bad in ({"gear": 20}, {"skid": 0}, {"blocked_wheels": ["XX"]},
                {"inverted_motors": [102]}, {"mm_per_count": [1, 2]}):
        with pytest.raises(TruthError):
            make_truth(bad)
