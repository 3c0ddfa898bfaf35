"""The bench's goals: a ratio to the floor of the same round, the median of the rounds
held to the limit, and the same ratio to a baseline clone's node beside it."""
from __future__ import annotations

import os
from typing import Dict

import pytest

from helpers import ROOT, bench_module

goals = bench_module("goals")


def lat(p99_ms: float) -> Dict:
    return {"command": {"p50": p99_ms / 3e3, "p99": p99_ms / 1e3}}


def cpu(percent: float) -> Dict:
    return {"cpu_percent": percent, "rss_kib": 50000}


def a_round(node_p99: float, node_cpu: float, base: bool = False) -> Dict:
    drivers = {"node": node_p99, "floor": 2.0, "relay": 1.6}
    if base:
        drivers["base"] = 2.2
    load = {"node": cpu(node_cpu), "floor": cpu(3.0)}
    return {"side": {"latency": {k: lat(v) for k, v in drivers.items()},
                     "cpu_10hz_cmd_50hz_fb": load, "cpu_line_rate_fb": load},
            "obeyed": {"node": {"n": 3, "p50": 0.55}, "floor": {"n": 3, "p50": 0.5}}}


def test_the_median_of_the_rounds_is_held_to_the_limit() -> None:
    rounds = [a_round(2.4, 3.0), a_round(1.8, 3.6), a_round(2.0, 3.3)]
    got = {g.name: g for g in goals.gather([goals.ros1_round(r) for r in rounds])}
    p99 = got["ROS 1 CtrlCmd->wire p99 vs rospy floor"]
    assert p99.values == pytest.approx([1.2, 0.9, 1.0])
    assert p99.value == pytest.approx(1.0) and p99.passed          # the median, not the mean
    relay = got["ROS 1 CtrlCmd->wire p99 vs bare relay"]
    assert abs(relay.value - 1.25) < 1e-9 and not relay.passed                # limit 1.2x
    assert abs(got["ROS 1 CPU 10/50 Hz vs rospy floor"].value - 1.1) < 1e-9
    assert "ROS 1 CPU 10/50 Hz vs roscpp twin" not in got                     # no twin ran
    assert abs(got["ROS 1 start -> 1st command obeyed vs floor"].value - 1.1) < 1e-9
    assert all(not g.base for g in got.values())                               # no baseline


def test_the_baseline_ratio_stands_beside_the_floor_ratio() -> None:
    rounds = [a_round(2.2, 3.0, base=True), a_round(2.42, 3.0, base=True)]
    found = goals.gather([goals.ros1_round(r) for r in rounds])
    p99 = next(g for g in found if g.name == "ROS 1 CtrlCmd->wire p99 vs rospy floor")
    assert [round(b, 3) for b in p99.base] == [1.0, 1.1]
    text = "\n".join(goals.lines(found))
    row = next(line for line in text.splitlines() if line.startswith(p99.name))
    assert row.split()[-1] == "1.05x"                         # the baseline's median
    assert "round 2" in text and "MISS" in row               # median 1.155x > 1.0x


def test_records_read_back_as_the_same_goals() -> None:
    found = goals.gather([goals.ros1_round(a_round(2.4, 3.0)), goals.ros1_round(
        a_round(1.8, 3.6))]) + [goals.gather([[goals.absolute("keepalive", 104.0, 110.0,
                                                               "ms")]])[0]]
    back = goals.from_records(goals.records(found))
    assert [(g.name, g.values, g.limit, g.unit) for g in back] == \
        [(g.name, g.values, g.limit, g.unit) for g in found]
    assert [g.passed for g in back] == [g.passed for g in found]


def test_the_detailed_table_holds_a_row_to_its_goal_limit(monkeypatch) -> None:
    monkeypatch.syspath_prepend(os.path.join(ROOT, "bench"))    # report imports goals
    report = bench_module("report")
    load = {name: dict(cpu(percent), wakeups_per_s=100.0)            # 1.27x floor, 1.9x twin
            for name, percent in (("node", 3.8), ("floor", 3.0), ("twin", 2.0))}
    rows = {row[0]: row for row in report.cpu_rows("10/50", load)}
    table = [rows["CPU, 10/50"][4], rows["CPU vs the C++ twin, 10/50"][4]]
    rnd = a_round(2.0, 3.8)
    rnd["side"]["cpu_10hz_cmd_50hz_fb"] = load
    found = {g.name: g.passed for g in goals.gather([goals.ros1_round(rnd)])}
    assert table == [found["ROS 1 CPU 10/50 Hz vs rospy floor"],
                     found["ROS 1 CPU 10/50 Hz vs roscpp twin"]] == [False, False]
