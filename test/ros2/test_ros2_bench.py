"""`make bench`'s ROS 2 part in miniature: the rclpy node beside the rclpy floor, every
figure reported, the ROS 1 node beside it when its results are given. No timing is
asserted here."""
from __future__ import annotations

import json
import os
import subprocess
import sys

from helpers import ROOT

ROWS = ("command latency", "feedback latency", "CPU, 10 Hz cmd + 50 Hz fb",
        "CPU, 10/50 Hz, odom unsubscribed", "odom topic, one subscriber", "RSS after the run",
        "keepalive gap, idle", "keepalive gap, beside 2 CPU hogs",
        "start-up, command -> 1st frame", "node threads", "floor threads",
        "vs ROS 1 node: CPU 10/50", "CPU vs unmanaged, 10/50 Hz", "command latency vs unmanaged",
        "ROS 2 CPU 10/50 Hz vs rclpy floor", "ROS 2 RSS over rclpy floor",
        "ROS 2 node CPU vs ROS 1 node", "ROS 1 CPU 10/50 Hz vs rospy floor")


def test_a_short_ros2_bench_reports_every_figure(tmp_path) -> None:
    ros1 = tmp_path / "ros1.json"
    side = {"cpu_10hz_cmd_50hz_fb": {"node": {"cpu_percent": 1.8, "rss_kib": 36000},
                                     "floor": {"cpu_percent": 1.6}},
            "latency": {"node": {"command": {"p50": 0.001, "p99": 0.002}},
                        "floor": {"command": {"p50": 0.001, "p99": 0.002}}}}
    ros1_goals = [{"goal": "ROS 1 CPU 10/50 Hz vs rospy floor", "rounds": [1.1, 1.2],
                   "value": 1.15, "limit": 1.1, "unit": "x", "pass": False, "baseline": None}]
    ros1.write_text(json.dumps({"side": side, "rounds": [{"side": side}, {"side": side}],
                                "goals": ros1_goals, "startup": {},
                                "keepalive_cpu_hog": {"max": 0.101}}))
    res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "ros2_bench.py"),
                          "--rounds", "2", "--commands", "100", "--cpu-seconds", "2",
                          "--keepalive-seconds", "2", "--startup-runs", "1", "--ros1", str(ros1),
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    for row in ROWS:
        assert row in res.stdout, row
    with open(str(tmp_path / "latest2.json")) as f:
        whole = json.load(f)
    r = whole["ros2"]
    assert len(whole["rounds"]) == 2 and "keepalive_idle" not in whole["rounds"][0]
    drivers = ("node", "floor", "managed")      # managed: configured and activated
    for window in ("cpu_10hz_cmd_50hz_fb", "cpu_10hz_cmd_50hz_fb_no_odom"):
        assert set(r[window]) == set(drivers)
        assert all(r[window][d]["cpu_percent"] > 0 for d in drivers)
    for d in drivers:
        assert r["latency"][d]["command"]["n"] > 50 and r["latency"][d]["feedback"]["n"] > 50
    assert r["startup"]["node"]["n"] == 1 and r["keepalive_cpu_hog"]["n"] > 0
    with open(str(tmp_path / "goals.json")) as f:
        goals = json.load(f)
    assert [g["goal"] for g in goals[:1]] == [ros1_goals[0]["goal"]]   # the file's ROS 1 one
    assert len(goals) == 1 + 6
    assert all(len(g["rounds"]) == 2 for g in goals[1:] if g["unit"] == "x")


def test_results_of_a_ros1_bench_without_rounds_are_refused_at_once(tmp_path) -> None:
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"side": {}, "startup": {}}))
    res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "ros2_bench.py"),
                          "--ros1", str(old), "--out", str(tmp_path)], capture_output=True,
                         text=True, timeout=60)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "written by a bench without rounds: run bench/ros1_bench.py again" in res.stderr
    assert not (tmp_path / "logs2").exists()                   # nothing was run


def test_a_baseline_clone_runs_beside_the_node_paired(tmp_path) -> None:
    """MCTRL_BENCH_BASELINE: another clone's node under the same load (here this clone's
    own scripts/, as a git worktree of an earlier commit would be)."""
    env = dict(os.environ, MCTRL_BENCH_BASELINE=ROOT)
    res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "ros2_bench.py"),
                          "--commands", "60", "--cpu-seconds", "2", "--keepalive-seconds", "1",
                          "--startup-runs", "1", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stdout + res.stderr
    for row in ("command latency vs baseline", "CPU vs baseline, 10/50 Hz",
                "CPU vs baseline, 10/50 Hz, odom unsubscribed"):
        assert row in res.stdout, row
    with open(str(tmp_path / "latest2.json")) as f:
        r = json.load(f)["ros2"]
    assert set(r["cpu_10hz_cmd_50hz_fb"]) == {"node", "floor", "managed", "base"}
    assert r["cpu_10hz_cmd_50hz_fb"]["base"]["cpu_percent"] > 0
