"""The keepalive writer: frames at a steady rate, at once on a command, at the timeout."""
from __future__ import annotations

import threading
import time
from typing import List, Tuple
from unittest import mock

import pytest

from helpers import wait_until
from mctrl_node.core import protocol as p
from mctrl_node.core.command import Drive
from mctrl_node.core.keepalive import KeepaliveWriter


def sides(frame: bytes) -> Tuple[int, int]:
    c = p.decode_command(frame)
    return c.left_rpm, c.right_rpm


class Wire:
    """A fake port: records (monotonic time, frame)."""

    def __init__(self) -> None:
        self.frames: List[Tuple[float, bytes]] = []
        self.lock = threading.Lock()

    def write(self, frame: bytes) -> bool:
        with self.lock:
            self.frames.append((time.monotonic(), frame))
        return True

    def since(self, t: float) -> List[Tuple[float, bytes]]:
        with self.lock:
            return [f for f in self.frames if f[0] >= t]


def test_writer_keepalive_poke_and_timeout_edge() -> None:
    """Keepalive ticks every 0.5 s; a command just after a tick times out at 0.3 s, and
    its stop goes out then, not at the next tick (0.5 s)."""
    wire = Wire()
    d = Drive(cmd_timeout=0.3)
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=2.0)
    w.start()
    try:
        assert wait_until(lambda: len(wire.frames) >= 2, 3.0)      # two ticks: on schedule
        n = len(wire.frames)
        assert wait_until(lambda: len(wire.frames) > n, 1.0)       # a tick just went out
        t0 = time.monotonic()
        d.set_wheel_rpm(250, 250, stamp=t0)
        w.poke()
        assert sides(wire.since(t0)[0][1]) == (250, 250)           # at once, from this thread
        assert wait_until(lambda: any(f == p.stop_frame() for _, f in wire.since(t0)), 2.0)
        first_stop = next(t for t, f in wire.since(t0) if f == p.stop_frame())
        assert 0.3 <= first_stop - t0 < 0.45, first_stop - t0
    finally:
        w.stop()
    assert not w._thread.is_alive()


def test_writer_coalesces_a_flood() -> None:
    wire = Wire()
    d = Drive(cmd_timeout=0.0)
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=10.0, min_gap=0.01)
    w.start()
    try:
        t0 = time.monotonic()
        for i in range(2000):
            d.set_wheel_rpm(i % 3000, i % 3000, stamp=time.monotonic())
            w.poke()
        assert wait_until(lambda: any(sides(f) == (1999, 1999) for _, f in wire.since(t0)), 2.0)
        elapsed = time.monotonic() - t0
        # never faster than min_gap: at most one frame per 10 ms, plus the first
        assert len(wire.since(t0)) <= elapsed / 0.01 + 2
    finally:
        w.stop()


def test_wall_clock_jump_changes_nothing() -> None:
    """Keepalive and timeout run on time.monotonic(): a jumping time.time() is ignored."""
    wire = Wire()
    d = Drive(cmd_timeout=0.4)
    rate = 20.0
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=rate)
    real_time = time.time
    start = time.monotonic()

    def jumping_wall_clock() -> float:
        # one hour back 0.1 s into the run, as an NTP step or a bad RTC would do
        return real_time() - (3600.0 if time.monotonic() - start > 0.1 else 0.0)

    with mock.patch("time.time", side_effect=jumping_wall_clock):
        w.start()
        try:
            t0 = time.monotonic()
            d.set_wheel_rpm(100, 100, stamp=t0)
            w.poke()
            assert wait_until(lambda: any(sides(f) == (100, 100) for _, f in wire.since(t0)), 1.0)
            assert wait_until(lambda: real_time() - time.time() > 3000, 1.0)  # jumped
            assert wait_until(lambda: any(f == p.stop_frame()
                                          for _, f in wire.since(t0 + 0.4)), 1.5)
            frames = wire.since(t0 + 0.05)
            running = [t for t, f in frames if sides(f) == (100, 100)]
            # the writer's clock reads before the wire's: half a tick of slack, not a tick
            assert running and max(running) < t0 + 0.4 + 0.5 / rate
        finally:
            w.stop()


def test_the_line_holds_at_most_one_frame_behind_the_one_it_sends() -> None:
    """A command right after a keepalive goes at once (it leaves the wire just behind
    it); a third frame within one frame time waits until the line has room for it."""
    now = [100.0]
    wire = Wire()
    d = Drive(cmd_timeout=0.0)
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=10.0, min_gap=0.01,
                        clock=lambda: now[0])
    w.send(now[0])                                          # a keepalive: 100.00-100.01
    for rpm in (5, 6):
        now[0] += 0.002
        d.set_wheel_rpm(rpm, rpm, stamp=now[0])
        w.poke()
    assert [sides(f) for _, f in wire.frames] == [(0, 0), (5, 5)]   # 6 waits
    # the writer thread sends it when the keepalive has left the wire, not a tick later
    assert w._due(next_tick=now[0] + 0.1, now=now[0]) == pytest.approx(100.01)
    w.send(100.01)
    assert sides(wire.frames[-1][1]) == (6, 6)


def test_a_frame_that_cannot_be_built_is_a_fault_and_the_writer_goes_on() -> None:
    wire = Wire()
    d = Drive(cmd_timeout=0.0)
    caught: List[BaseException] = []
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=20.0, on_fault=caught.append)
    real = d.frame
    broken = {"left": 2}

    def frame(now: float, since: object) -> bytes:
        if broken["left"]:
            broken["left"] -= 1
            raise ZeroDivisionError("division by zero")
        return real(now, since)  # type: ignore[arg-type]
    with mock.patch.object(d, "frame", frame):
        w.start()
        try:
            assert wait_until(lambda: len(wire.frames) >= 5, 3.0)
        finally:
            w.stop()
    assert [type(e) for e in caught] == [ZeroDivisionError] * 2 and not w.fault


def test_without_a_fault_handler_the_writer_sends_a_stop_and_ends() -> None:
    """The panel's writer: a frame it cannot build ends it, on a stop frame."""
    wire = Wire()
    d = Drive(cmd_timeout=0.0)
    w = KeepaliveWriter(d, wire.write, lambda: 0.0, rate=20.0)
    d.set_wheel_rpm(300, 300, stamp=time.monotonic())
    with mock.patch.object(d, "frame", side_effect=OverflowError("too big")):
        w.start()
        assert wait_until(lambda: not w._thread.is_alive(), 3.0)
    assert w.fault == "OverflowError: too big"
    assert [f for _, f in wire.frames] == [p.stop_frame()]
