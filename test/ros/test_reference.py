"""``mctrl-tool calibrate --reference``: the true pose of the emulated chassis on a ROS 1
topic (``mctrl-sim --pose-topic``) stands in for the person's answers."""
from __future__ import annotations

import json
import os
import sys

import pytest

from helpers import ROOT, wait_until
from mctrl_node.sim import harness
from technician import Technician


def test_calibrate_reads_the_straight_and_the_turn_off_a_pose_topic(roscore, tmp_path) -> None:
    link = str(tmp_path / "tty")
    sim = harness.spawn([sys.executable, os.path.join(ROOT, "scripts", "mctrl-sim"), "--link",
                         link, "--set", "mm_per_count=0.5", "--set", "skid=1.5",
                         "--pose-topic", "/truth"], roscore.env(), str(tmp_path / "sim.log"))
    try:
        assert wait_until(lambda: os.path.exists(link), 20.0)
        out = str(tmp_path / "c.json")
        tech = Technician(["calibrate", link, "--yes", "--reference", "/truth",
                           "--distance", "0.5", "--turns", "1", "--speed", "0.5",
                           "--json", out], lambda q: None)
        assert tech.wait(120.0) == 1, tech.transcript
        assert not tech.questions                        # the topic answered them all
        params = json.load(open(out))["params"]
        assert params["mm_per_count"] == pytest.approx(0.5, rel=0.01)
        assert params["wheel_separation_multiplier"] == pytest.approx(1.5, rel=0.02)
    finally:
        harness.stop_process(sim)
