"""``make bench`` in miniature: it runs end to end and reports every figure against the
lean floor (and the C++ twin where it can be built). No timing is asserted here."""
from __future__ import annotations

import json
import os
import subprocess
import sys

from helpers import LONG_ROS_FREE, ROOT

ROWS = ("frame path, in process", "command latency", "feedback latency",
        "CPU, 10 Hz cmd + 50 Hz fb",
        "CPU, line-rate fb", "CPU, 10/50 Hz, odom unsubscribed", "odom topic, one subscriber",
        "RSS after the run", "keepalive gap, idle", "keepalive gap, beside 2 CPU hogs",
        "start-up, rosrun -> 1st frame", "node threads", "floor threads",
        "ROS 1 CPU 10/50 Hz vs rospy floor", "ROS 1 CtrlCmd->wire p99 vs rospy floor",
        "ROS 1 CtrlCmd->wire p99 vs bare relay", "ROS 1 CtrlCmd->wire p50 vs rospy floor",
        "ROS 1 RSS vs rospy floor", "ROS 1 start -> 1st command obeyed vs floor",
        "ROS 1 keepalive max beside 2 CPU hogs", "round 1", "round 2", "median",
        "node GIL held at 10/50 Hz, odom subscribed")


@LONG_ROS_FREE
def test_a_short_bench_reports_every_figure(tmp_path) -> None:
    res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "ros1_bench.py"),
                          "--rounds", "2", "--commands", "100", "--cpu-seconds", "2",
                          "--keepalive-seconds", "2", "--startup-runs", "1",
                          "--out", str(tmp_path)], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    for row in ROWS:
        assert row in res.stdout, row
    with open(str(tmp_path / "latest.json")) as f:
        r = json.load(f)
    drivers = {"node", "floor", "relay"} | ({"twin"} if r["twin"] == "built" else set())
    if r["twin"] != "built":
        assert "no C++ twin: " in res.stdout                # said in one line, went on
    assert len(r["rounds"]) == 2 and r["side"] == r["rounds"][-1]["side"]
    side = r["side"]
    assert set(side["latency"]) == drivers
    for window in ("cpu_10hz_cmd_50hz_fb", "cpu_line_rate_fb", "cpu_10hz_cmd_50hz_fb_no_odom"):
        assert set(side[window]) == drivers
        assert all(side[window][d]["cpu_percent"] > 0 for d in drivers)
    for d in drivers:
        assert side["latency"][d]["command"]["n"] > 50      # paired samples arrived
        if d != "relay":                                    # it reads nothing
            assert side["latency"][d]["feedback"]["n"] > 50
    assert r["startup"]["node"]["n"] == 1 and r["keepalive_idle"]["n"] > 0
    assert {k: v["n"] for k, v in r["startup"]["obeyed"].items()} == {"node": 1, "floor": 1}
    with open(str(tmp_path / "goals.json")) as f:
        goals = json.load(f)
    assert all(set(g) == {"goal", "rounds", "value", "limit", "unit", "pass", "baseline"}
               for g in goals)
    assert len(goals) == 7 + (r["twin"] == "built")
    ratios = [g for g in goals if g["unit"] == "x"]
    assert all(len(g["rounds"]) == 2 for g in ratios)      # one value a round
    assert all(("pass" if g["pass"] else "MISS") in res.stdout for g in goals)
    assert r["goals"] == goals
    assert "gil" in side and "gil" not in r["rounds"][0]["side"]    # sampled in the last
    if "why" not in side["gil"]:
        assert "mctrl-link-reader" in side["gil"]["shares"]
