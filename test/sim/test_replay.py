"""Replay of a capture's controller side: timing, speed, loop, and the host comparison."""
from __future__ import annotations

import os
from typing import Callable

import pytest

from helpers import ROOT, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.core.capture import CaptureError, Chunk, load_capture
from mctrl_node.sim import emulator
from mctrl_node.sim.replay import Replay, collapse, compare

CAPTURE = os.path.join(ROOT, "test", "ros", "captures", "drive.cap")
CHUNKS = [Chunk(1.0, "<", b"a"), Chunk(1.1, ">", b"x"), Chunk(1.5, "<", b"b"),
          Chunk(2.0, "<", b"c")]


def test_chunks_come_due_at_their_time_scaled_by_speed() -> None:
    r = Replay(CHUNKS, speed=2.0)
    assert r.next_due() is None and r.take(50.0) == []      # not started
    r.start(10.0)
    assert r.take(10.0) == [b"a"]
    assert r.next_due() == pytest.approx(10.25)
    assert r.take(10.2) == [] and r.take(10.6) == [b"b", b"c"]
    assert r.done.is_set() and r.next_due() is None and r.sent == 3


def test_loop_starts_again_one_interval_after_the_end() -> None:
    r = Replay(CHUNKS, loop=True)
    r.start(0.0)
    assert r.take(1.0) == [b"a", b"b", b"c"]
    assert not r.done.is_set() and r.rounds == 1
    assert r.next_due() == pytest.approx(1.5)       # span 1.0 s + mean interval 0.5 s
    assert r.take(1.5) == [b"a"]


def test_a_capture_without_controller_bytes_is_refused() -> None:
    with pytest.raises(CaptureError):
        Replay([Chunk(0.0, ">", b"x")])


def test_compare_collapses_keepalive_repeats() -> None:
    go, stop = (p.decode_command(p.encode_command(*s)) for s in ((100, 100), (0, 0)))
    assert collapse([stop, stop, go, go, go, stop]) == [
        (0, 0, 0, 0), (1, 100, 1, 100), (0, 0, 0, 0)]
    assert "the same sequence of 2 distinct" in compare([stop, go, go], [stop, stop, go])
    other = p.decode_command(p.encode_command(100, 90))
    assert "differ at distinct command 2" in compare([stop, go], [stop, stop, stop, other])
    assert "agree as far as both go" in compare([stop, go], [stop, stop])


def test_the_emulator_plays_a_capture_on_its_pty(tmp_path) -> None:
    import serial
    replay = Replay(load_capture(CAPTURE), speed=4.0)
    emu = emulator.Emulator(link_path=str(tmp_path / "tty"), replay=replay).start()
    try:
        ser = serial.Serial(emu.path, 115200, timeout=0.1)
        parser = p.FeedbackParser()
        frames: list = []

        def read_until(done: Callable[[], bool]) -> bool:
            frames.extend(parser.feed(ser.read(4096)))
            return done()
        replay.start(emulator.time.monotonic())
        assert wait_until(lambda: read_until(replay.done.is_set), 10.0)
        assert wait_until(lambda: read_until(lambda: len(frames) >= 119), 2.0)
        ser.close()
    finally:
        emu.stop()
    assert len(frames) == 119 and parser.stats.checksum_errors == 1
