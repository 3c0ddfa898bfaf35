"""The capture format: written by the link's tap, read back chunk by chunk."""
from __future__ import annotations

import pytest

from mctrl_node.core.capture import (
    CAP_REACHED,
    FROM_CONTROLLER,
    MAGIC,
    TO_CONTROLLER,
    CaptureError,
    CaptureWriter,
    Chunk,
    load_capture,
)


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_round_trip_with_monotonic_offsets(tmp_path) -> None:
    clock = Clock()
    path = str(tmp_path / "a.cap")
    w = CaptureWriter(path, port="/dev/ttyUSB0", baud=115200, clock=clock)
    clock.t = 100.25
    w.record(FROM_CONTROLLER, b"\x88\xbb\x2d")
    clock.t = 100.5
    w.record(TO_CONTROLLER, b"\x66\xaa")
    w.record(TO_CONTROLLER, b"")            # nothing read: no line
    w.close()
    text = open(path).read().splitlines()
    assert text[0].startswith(MAGIC + " port=/dev/ttyUSB0 baud=115200 started=")
    assert text[1:] == ["0.250000 < 88 BB 2D", "0.500000 > 66 AA"]
    assert load_capture(path) == [Chunk(0.25, "<", b"\x88\xbb\x2d"), Chunk(0.5, ">", b"\x66\xaa")]


def test_the_size_cap_stops_with_one_line(tmp_path) -> None:
    path = str(tmp_path / "b.cap")
    w = CaptureWriter(path, max_bytes=200, clock=Clock())
    for _ in range(50):
        w.record(FROM_CONTROLLER, bytes(10))
    w.close()
    lines = open(path).read().splitlines()
    assert w.capped and lines[-1] == CAP_REACHED.format(200)
    assert len(lines) < 10 and len(load_capture(path)) == len(lines) - 2


@pytest.mark.parametrize("text,needle", [
    ("hello\n", "is not a capture"),
    (MAGIC + "\n0.1 < 88 ZZ\n", "line 2"),
    (MAGIC + "\n0.1 ? 88\n", "direction must be"),
    (MAGIC + "\nfast < 88\n", "line 2"),
])
def test_bad_files_say_where(tmp_path, text: str, needle: str) -> None:
    path = tmp_path / "c.cap"
    path.write_text(text)
    with pytest.raises(CaptureError, match=needle):
        load_capture(str(path))


def test_a_missing_file_is_a_capture_error(tmp_path) -> None:
    with pytest.raises(CaptureError, match="cannot read"):
        load_capture(str(tmp_path / "none.cap"))
