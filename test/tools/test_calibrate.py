"""``mctrl-tool calibrate`` on the floor of an emulated chassis whose truth is not the
manual's: the straight run, the rotation and UMBmark find what the truth says, and the
odometry made from the written file closes a square ten times better."""
from __future__ import annotations

import json
import math
import os
import random
import signal
from typing import Optional, cast

import pytest

from helpers import LONG_ROS_FREE, ROOT, wait_until
from mctrl_node.core.settings import make_settings
from mctrl_node.sim.emulator import Emulator
from mctrl_node.sim.truth import Truth
from mctrl_node.tools import umbmark
from mctrl_node.tools.calibrate import OdometryDriver
from mctrl_node.tools.params_file import read_params
from mctrl_node.tools.session import Session
from seeded import FAST, ROUGH, Made
from technician import Technician, start_pose_answers

#: Half a millimetre per count, gear 20, a skid of 1.6, a left wheel 1 % larger.
FLOOR = Truth(gear_ratio=20.0, mm_per_count=(0.5,) * 4, skid=1.6,
              left_wheel_diameter=0.26 * 1.01)
#: These drive the emulated chassis in real time: the ROS 1 legs run them (the longest,
#: LONG_ROS_FREE, once per machine), not again beside the ROS 2 node.
pytestmark = pytest.mark.skipif(os.environ.get("ROS_VERSION") == "2",
                                reason="ROS-free and run by the ROS 1 legs")


def relative(start, end):
    """``end`` in the frame of ``start`` (x, y, theta of either)."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    c, s = math.cos(start[2]), math.sin(start[2])
    return dx * c + dy * s, -dx * s + dy * c


def square_error(emu: Emulator, settings_file: str, size: float) -> float:
    """UMBmark's E_max,syst of the odometry these settings make (as the node makes it,
    ``core.odometry``): one square each way, the odometry's end against the true one."""
    s = make_settings(read_params(settings_file), {})
    errors = {}
    with Session(emu.path, 115200) as session:
        driver = OdometryDriver(session, s, 0.5, 1.0)
        driver.start()
        for direction in (-1.0, 1.0):
            true0, odo0 = emu.firmware.pose, driver.state
            for _ in range(4):
                driver.straight(size)
                driver.turn(direction * math.pi / 2.0)
            true = relative(true0, emu.firmware.pose)
            odo = relative((odo0.x, odo0.y, odo0.theta),
                           (driver.state.x, driver.state.y, driver.state.theta))
            errors[direction] = [(true[0] - odo[0], true[1] - odo[1])]
    return umbmark.e_max(errors[-1.0], errors[1.0])


@LONG_ROS_FREE
def test_straight_rotate_and_umbmark_find_the_truth_and_close_the_square(tmp_path) -> None:
    target = str(tmp_path / "robot.yaml")
    with Emulator(truth=FLOOR) as emu:
        tech = Technician(["calibrate", emu.path, "--yes", "--umbmark", "--runs", "1",
                           "--size", "0.5", "--distance", "2", "--turns", "1", "--pause", "0",
                           "--json", str(tmp_path / "c.json"),
                           "-c", ROOT + "/config/mctrl.yaml", "--write", target] + FAST,
                          start_pose_answers(emu))
        assert tech.wait(240.0) == 1, tech.transcript
        last = emu.last_command()
        assert last is not None and last.is_stop
        got = json.load(open(str(tmp_path / "c.json")))["params"]
        mean_mm = 0.5 * (1.01 + 1.0) / 2.0                 # the two sides' mean travel
        assert got["mm_per_count"] == pytest.approx(mean_mm, rel=0.003)
        assert got["gear_ratio"] == pytest.approx(20.0 / ((1.01 + 1.0) / 2.0), rel=0.005)
        assert got["wheel_separation_multiplier"] == pytest.approx(1.6, rel=0.02)
        ratio = got["right_wheel_radius_multiplier"] / got["left_wheel_radius_multiplier"]
        assert ratio == pytest.approx(1.0 / 1.01, rel=0.003)
        before = json.load(open(str(tmp_path / "c.json")))["measured"]["umbmark_e_max_m"]
        after = square_error(emu, target, 0.5)
    assert after < before / 10.0, (before, after)


def test_a_tool_held_up_in_the_cruise_still_finds_the_gear(tmp_path) -> None:
    """The tool stopped for 0.3 s as its cruise is measured from (a busy machine), less
    than the controller's watchdog: the frames of that time arrive in one burst, and the
    gear ratio is still within 0.5 % (a plain fit of the arrival times made it 22.4 to
    23.3, up to 17 % off). On the default 2 m run: after a stop in a 1 m run's cruise only
    about 0.4 s of frames are left to fit: 16 runs spread from -0.22 to +0.43 % (one run
    elsewhere +0.67 %); at 2 m, 32 runs (half beside a CPU hog) from -0.08 to +0.06 %."""
    out = str(tmp_path / "c.json")
    with Emulator(truth=FLOOR) as emu:
        tech = Technician(["calibrate", emu.path, "--yes", "--distance", "2", "--turns",
                           "0.25", "--json", out, "-c", ROOT + "/config/mctrl.yaml"] + FAST,
                          start_pose_answers(emu))
        assert wait_until(lambda: any(c.left_rpm or c.right_rpm
                                      for c in emu.commands_since(0.0)), 30.0)
        start = emu.firmware.pose

        def driven(metres: float) -> bool:
            pose = emu.firmware.pose
            return math.hypot(pose.x - start.x, pose.y - start.y) >= metres
        assert wait_until(lambda: driven(0.15), 30.0)      # where the cruise is measured from
        tech.signal(signal.SIGSTOP)
        try:
            assert wait_until(lambda: driven(0.27), 5.0)      # about 0.3 s: the watchdog is 0.5
        finally:
            tech.signal(signal.SIGCONT)
        assert tech.wait(120.0) == 1, tech.transcript
    got = json.load(open(out))["params"]
    assert got["gear_ratio"] == pytest.approx(20.0 / ((1.01 + 1.0) / 2.0), rel=0.005)


def test_a_slow_down_below_the_deadband_does_not_stall_short_of_the_goal() -> None:
    """A 100 RPM deadband (the settings' gear makes the least speed 23 motor RPM) and
    20 Hz feedback: the slow-down at a goal ends below the deadband and the wheels stop
    short of it; the least speed is raised while the robot stands, and the run and the
    turn end where they should."""
    with Emulator(truth=Truth(deadband=100.0, feedback_rate=20.0)) as emu:
        tech = Technician(["calibrate", emu.path, "--yes", "--distance", "0.5", "--turns",
                           "0.25"] + FAST, start_pose_answers(emu))
        assert tech.wait(120.0) == 0, tech.transcript
    assert "straight: " in tech.transcript and "rotate: " in tech.transcript


class Recorded:
    """A session's record, read back: samples in arrival order."""

    def __init__(self, samples) -> None:
        self.samples = samples

    def since(self, t: float):
        return [x for x in self.samples if x.t >= t]


@pytest.mark.parametrize("seconds, hold", [(3.0, 0.06), (1.5, 0.2)])
def test_counts_per_turn_is_not_bent_by_frames_that_arrive_late(seconds: float,
                                                                 hold: float) -> None:
    """A busy machine reads frames late and unevenly: up to 5 ms each, and as the
    cruise is measured from, the reader held for ``hold`` s (those frames arrive
    together). The counts per motor turn stay within 0.5 %, in a long cruise and in one
    as short as a 1 m run's (where a plain fit was 16 % off)."""
    from mctrl_node.tools.measure import Sample
    cpr, rpm, hz = 81.68, 300, 50.0
    rng = random.Random(7)
    frames = []
    for i in range(int(seconds * hz)):
        made = int(cpr * rpm / 60.0 * i / hz)
        t = i / hz + rng.uniform(0.0, 0.005)
        if 0.6 <= i / hz < 0.6 + hold:                  # CRUISE_SETTLE after 0.1 s
            t = 0.6 + hold - 1e-4 + i * 1e-6
        frames.append(Sample(t, (made, made, made, made), 0x31))
    session = cast(Session, Recorded(sorted(frames)))      # all the driver reads of it
    driver = OdometryDriver(session, make_settings({}, {}), 0.5, 1.0)
    driver.cruise = [(i / hz, rpm, rpm) for i in range(int(0.1 * hz), int((seconds - 0.1) * hz))]
    assert driver.counts_per_turn() == pytest.approx(cpr, rel=0.005)


@pytest.mark.parametrize("how", ["SIGINT", "EOF"])
def test_every_way_out_ends_in_a_stop_frame(how: str) -> None:
    with Emulator(truth=FLOOR) as emu:
        def answer(question: str) -> Optional[str]:
            return None if how == "EOF" else "yes"
        tech = Technician(["calibrate", emu.path, "--distance", "5"], answer)
        if how == "SIGINT":
            assert wait_until(lambda: any(c.left_rpm or c.right_rpm
                                          for c in emu.commands_since(0.0)), 30.0)
            tech.signal(signal.SIGINT)
        assert tech.wait(30.0) == 3, tech.transcript
        last = emu.last_command()
        assert last is not None and last.is_stop


@pytest.mark.skipif(not os.environ.get("MCTRL_SOAK"), reason="make soak: ~12 min of driving")
def test_full_umbmark_at_the_defaults(tmp_path) -> None:
    """Borenstein's own protocol: 4 m squares, five each way, at the default speeds."""
    with Emulator(truth=FLOOR) as emu:
        out = str(tmp_path / "c.json")
        tech = Technician(["calibrate", emu.path, "--yes", "--umbmark", "--pause", "0",
                           "--json", out], start_pose_answers(emu))
        assert tech.wait(1800.0) == 1, tech.transcript
        got = json.load(open(out))["params"]
    ratio = got["right_wheel_radius_multiplier"] / got["left_wheel_radius_multiplier"]
    assert ratio == pytest.approx(1.0 / 1.01, rel=0.003)
    assert got["wheel_separation_multiplier"] == pytest.approx(1.6, rel=0.02)


def noise_run(tmp_path, runs: int, timeout: float):
    out = str(tmp_path / "c.json")
    with Emulator(truth=ROUGH) as emu:
        tech = Technician(["calibrate", emu.path, "--yes", "--distance", "1", "--turns", "1",
                           "--noise", str(runs), "--noise-distance", "0.5",
                           "--json", out] + FAST, start_pose_answers(emu))
        code = tech.wait(timeout)
        last = emu.last_command()
    assert last is not None and last.is_stop
    with open(out) as f:
        return code, json.load(f), tech


def test_noise_runs_measure_both_variances_with_intervals(seeded_calibrate: Made) -> None:
    """Two runs of each kind (after a UMBmark square each way): the tool asks, fits, and
    reports both variances, each with its interval, and AMCL's four alphas (how exact 30
    runs are: make soak and test/tools/test_noise.py)."""
    got, tech = seeded_calibrate.json(), seeded_calibrate
    assert tech.code in (0, 1), tech.transcript
    for name in ("odom_travel_variance", "odom_turn_variance"):
        assert got["params"][name] > 0
        low, high = got["measured"][name + "_95"]
        assert high is None or high > got["params"][name]
    assert abs(got["measured"]["noise_heading_share"]) < 0.1, got["measured"]
    assert "noise: each heading the runs counted was" in tech.transcript
    assert got["measured"]["noise_runs"] == 6 and len(got["measured"]["amcl_alpha1_4"]) == 4
    assert "nav2 AMCL alpha1-alpha4" in tech.transcript


@pytest.mark.skipif(not os.environ.get("MCTRL_SOAK"), reason="make soak: ~15 min of driving")
def test_thirty_noise_runs_find_the_floors_variances(tmp_path) -> None:
    """--noise 30, every end measured exactly (the truth answers): both variances within
    a factor of 1.5 of the floor's, each interval holding it."""
    code, got, tech = noise_run(tmp_path, 30, 2400.0)
    assert code in (0, 1), tech.transcript
    for name, truth in (("odom_travel_variance", ROUGH.floor_travel_variance),
                        ("odom_turn_variance", ROUGH.floor_turn_variance)):
        value = got["params"][name]
        low, high = got["measured"][name + "_95"]
        assert truth / 1.5 <= value <= truth * 1.5, (name, value, low, high)
        assert low is not None and high is not None and low <= truth <= high
