"""The stamp tests' own judge of their truth (test/honesty.py): an emulated timer that
skipped frames is told apart from one that kept time."""
from __future__ import annotations

from typing import List

from honesty import timer_skips
from mctrl_node.sim.emulator import Made

PERIOD = 0.05


def timer(times: List[float]) -> List[Made]:
    return [Made(t, None) for t in times]     # the counts are not looked at


def test_a_timer_that_kept_time_skipped_nothing() -> None:
    assert timer_skips(timer([10.0 + PERIOD * k for k in range(200)]), 0.0) == []


def test_a_timer_held_up_past_its_catch_up_is_found_where_it_skipped() -> None:
    before = [10.0 + PERIOD * k for k in range(100)]
    after = [before[-1] + 1.2 + PERIOD * k for k in range(100)]
    skips = timer_skips(timer(before + after), 0.0)
    assert len(skips) == 1
    when, gap = skips[0]
    assert when == before[-1] and abs(gap - 1.2) < 1e-9


def test_a_skip_before_the_held_drive_is_not_counted() -> None:
    before = [10.0 + PERIOD * k for k in range(100)]
    after = [before[-1] + 1.2 + PERIOD * k for k in range(100)]
    assert timer_skips(timer(before + after), after[0]) == []
    assert timer_skips(timer([]), 0.0) == []
