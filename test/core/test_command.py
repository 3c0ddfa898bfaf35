"""control.Drive and control.Writer: what is sent and when, without ROS or a port."""
from __future__ import annotations

import threading
import time
from typing import List, Tuple
from unittest import mock

from conftest import wait_until
from mctrl_node import control, protocol as p


def sides(frame: bytes) -> Tuple[int, int]:
    c = p.decode_command(frame)
    return c.left_rpm, c.right_rpm


def test_stop_until_a_command_arrives() -> None:
    d = control.Drive()
    assert d.frame(10.0, connected_since=0.0) == p.stop_frame()


def test_command_directions_and_clamp() -> None:
    d = control.Drive(left_dir=-1, right_dir=1, max_rpm=1000)
    d.update(500, 5000, stamp=1.0)
    assert sides(d.frame(1.1, 0.0)) == (-500, 1000)


def test_one_side_message_changes_only_that_side() -> None:
    d = control.Drive()
    d.update(100, 200, stamp=1.0)
    d.update(None, -50, stamp=1.1)
    assert sides(d.frame(1.2, 0.0)) == (100, -50)


def test_timeout_stops_both_sides_and_zero_disables_it() -> None:
    d = control.Drive(cmd_timeout=0.5)
    d.update(100, 100, stamp=1.0)
    assert sides(d.frame(1.49, 0.0)) == (100, 100)
    assert d.deadline(1.2) == 1.5
    assert d.frame(1.5, 0.0) == p.stop_frame()
    assert d.timed_out(1.6) and d.deadline(1.6) is None
    d0 = control.Drive(cmd_timeout=0.0)
    d0.update(100, 100, stamp=1.0)
    assert sides(d0.frame(1000.0, 0.0)) == (100, 100)
    assert d0.deadline(1.0) is None


def test_stale_command_never_restarts_wheels_after_reconnect() -> None:
    d = control.Drive(cmd_timeout=0.0)
    d.update(300, 300, stamp=1.0)
    assert d.frame(2.0, connected_since=5.0) == p.stop_frame()   # command older than link
    d.update(None, 40, stamp=6.0)                                 # fresh, right side only
    assert sides(d.frame(6.1, connected_since=5.0)) == (0, 40)    # stale left stays 0
    assert d.frame(6.1, connected_since=None) == p.stop_frame()   # not connected


def test_bumper_bits_follow_settings() -> None:
    d = control.Drive(front_bumper=False, rear_bumper=True)
    d.update(10, 10, stamp=0.0)
    c = p.decode_command(d.frame(0.1, 0.0))
    assert not c.front_bumper_enabled and c.rear_bumper_enabled
    assert not p.decode_command(d.stop_frame()).front_bumper_enabled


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
    wire = Wire()
    d = control.Drive(cmd_timeout=0.3)
    w = control.Writer(d, wire.write, lambda: 0.0, rate=20.0)
    w.start()
    try:
        assert wait_until(lambda: len(wire.frames) >= 3, 2.0)
        t0 = time.monotonic()
        d.update(250, 250, stamp=t0)
        w.poke()
        assert wait_until(lambda: any(sides(f) == (250, 250) for _, f in wire.since(t0)), 1.0)
        assert wait_until(lambda: any(f == p.stop_frame() for _, f in wire.since(t0 + 0.3)), 1.0)
        first_stop = next(t for t, f in wire.since(t0) if f == p.stop_frame())
        # the stop goes out at the timeout, not at the next keepalive tick
        assert first_stop - t0 < 0.3 + 0.04
    finally:
        w.stop()
    assert not w._thread.is_alive()


def test_writer_coalesces_a_flood() -> None:
    wire = Wire()
    d = control.Drive(cmd_timeout=0.0)
    w = control.Writer(d, wire.write, lambda: 0.0, rate=10.0, min_gap=0.01)
    w.start()
    try:
        t0 = time.monotonic()
        for i in range(2000):
            d.update(i % 3000, i % 3000, stamp=time.monotonic())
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
    d = control.Drive(cmd_timeout=0.4)
    w = control.Writer(d, wire.write, lambda: 0.0, rate=20.0)
    real_time = time.time
    start = time.monotonic()

    def jumping_wall_clock() -> float:
        # one hour back 0.1 s into the run, as an NTP step or a bad RTC would do
        return real_time() - (3600.0 if time.monotonic() - start > 0.1 else 0.0)

    with mock.patch("time.time", side_effect=jumping_wall_clock):
        w.start()
        try:
            t0 = time.monotonic()
            d.update(100, 100, stamp=t0)
            w.poke()
            assert wait_until(lambda: any(sides(f) == (100, 100) for _, f in wire.since(t0)), 1.0)
            assert wait_until(lambda: real_time() - time.time() > 3000, 1.0)  # jumped
            assert wait_until(lambda: any(f == p.stop_frame() for _, f in wire.since(t0 + 0.4)), 1.5)
            frames = wire.since(t0 + 0.05)
            running = [t for t, f in frames if sides(f) == (100, 100)]
            assert running and max(running) < t0 + 0.4
        finally:
            w.stop()
