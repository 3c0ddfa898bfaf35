"""The latency commands' pacing: never a burst to catch up after a pause (a burst faster
than the wire measures the line, and the node rightly sends only the newest of it)."""
from __future__ import annotations

import time

from helpers import bench_module


def test_after_a_pause_the_next_command_is_a_period_from_now() -> None:
    paced = bench_module("ros1_bench").paced
    behind = time.monotonic() - 0.3              # a 0.3 s collection between blocks
    start = time.monotonic()
    moments = [paced(behind, 0.02)]
    for _ in range(3):
        moments.append(paced(moments[-1], 0.02))
    assert moments[0] >= start                   # on from now, not 15 periods behind
    # the three after it each waited its period: no two commands in one instant
    assert time.monotonic() - start >= 3 * 0.02 - 1e-3
    assert all(b - a >= 0.02 - 1e-9 for a, b in zip(moments[1:], moments[2:]))
