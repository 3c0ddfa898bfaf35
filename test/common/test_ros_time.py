"""A moment of the monotonic clock on the node's ROS clock: wall time, and a sim clock
that stands still or runs at another rate."""
from __future__ import annotations

from typing import Any, Callable, List

from mctrl_node.common.ros_time import NS, RosTime


def clock(values: List[Any]) -> Callable[[], Any]:
    it = iter(values)
    return lambda: next(it)


def reader(ros: List[int], mono: List[float]) -> RosTime:
    return RosTime(clock(ros), clock(mono))


def test_wall_time_is_the_reading_less_the_age() -> None:
    rt = reader([1000 * NS + 0, 1000 * NS + 50_000_000], [10.0, 10.05])
    rt.read()
    rt.read()
    assert rt.at(10.03) == 1000 * NS + 30_000_000
    assert rt.at(10.05) == 1000 * NS + 50_000_000
    assert rt.at(9.99) == 1000 * NS - 10_000_000             # before both: the wall's rate


def test_a_sim_clock_standing_still_stamps_its_time() -> None:
    rt = reader([1000 * NS] * 3, [5.0, 5.05, 5.1])
    for _ in range(3):
        rt.read()
    assert rt.at(5.07) == 1000 * NS and rt.at(5.1) == 1000 * NS


def test_a_sim_clock_at_half_rate_is_read_at_its_own_rate() -> None:
    rt = reader([0, NS // 2], [0.0, 1.0, 1.0005])
    rt.read()
    rt.read()
    assert rt.at(0.5) == NS // 4
    rt.read()                           # a burst's next frame: no reading taken
    assert rt.at(1.0) == NS // 2


def test_on_the_wall_clock_a_frame_is_the_wall_time_less_its_age() -> None:
    import time
    rt = RosTime(clock([]), time.monotonic, wall=lambda: True)   # no sim clock read
    age = 0.15
    before = time.time_ns()
    at = rt.now_at(time.monotonic() - age)
    after = time.time_ns()
    assert before - age * NS - 1e6 <= at <= after - age * NS + 1e6


def test_under_sim_time_now_at_reads_the_sim_clock() -> None:
    rt = RosTime(clock([1000 * NS, 1000 * NS]), clock([5.0, 5.05]),
                 wall=lambda: False)
    assert rt.now_at(5.0) == 1000 * NS
    assert rt.now_at(5.03) == 1000 * NS        # standing still


def test_on_the_wall_clock_stamps_stay_increasing_through_the_reads_jitter() -> None:
    # two frames 1 us apart, the wall clock read 5 us late the first time: the second
    # stamp would be 4 us before the first
    mono = clock([10.0, 10.0])
    wall = clock([1000 * NS + 5_000, 1000 * NS + 1_000])
    rt = RosTime(clock([]), mono, wall=lambda: True, wall_ns=wall)
    first, second = rt.now_at(10.0), rt.now_at(10.0 + 1e-6)
    assert second - first >= 1_000       # a microsecond: apart as float seconds too


def test_on_the_wall_clock_a_clock_set_back_is_followed() -> None:
    mono = clock([10.0, 10.05])
    wall = clock([1000 * NS, 990 * NS])
    rt = RosTime(clock([]), mono, wall=lambda: True, wall_ns=wall)
    rt.now_at(10.0)
    assert rt.now_at(10.05) == 990 * NS
