"""The warning throttle both nodes log through."""
from __future__ import annotations

from mctrl_node.common.throttle import Throttle


def test_the_throttle_lets_each_kind_through_once_per_period() -> None:
    t = Throttle(period=60.0)
    assert t.due([("a", "one"), ("b", "two")]) == ["one", "two"]
    assert t.due([("a", "one again"), ("c", "three")]) == ["three"]
