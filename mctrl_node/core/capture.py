"""Captures of the serial traffic: every byte both ways, with monotonic timestamps.

No ROS. The format is text, one line per chunk (one read or one write), so a person can
read and diff it (docs/capture.md)::

    # mctrl-capture 1 port=/dev/ttyUSB0 baud=115200 started=2026-12-14T15:20:01
    0.000213 < 88 BB 2D 00 00 ...
    0.012377 > 66 AA 0B 03 05 ...

time: seconds since the capture started (``time.monotonic()``); direction: ``<`` from
the controller to the host, ``>`` from the host to the controller; then the bytes in hex.
A size cap stops a forgotten capture from filling the disk: past it, one last comment
line says so and nothing more is written.
"""
from __future__ import annotations

import datetime
import threading
import time
from typing import Callable, Iterator, List, NamedTuple, Optional, TextIO

MAGIC = "# mctrl-capture 1"
FROM_CONTROLLER = "<"
TO_CONTROLLER = ">"
DIRECTIONS = (FROM_CONTROLLER, TO_CONTROLLER)
#: The default size cap of a capture file, bytes (about 10 minutes at the full line rate).
DEFAULT_MAX_BYTES = 64 * 1024 * 1024
CAP_REACHED = "# capture stopped: size cap of {} bytes reached"


class CaptureError(ValueError):
    """A file that is not a capture, or a line that does not parse; says where."""


class Chunk(NamedTuple):
    """One read or write: seconds since the start, direction, the bytes."""

    time: float
    direction: str
    data: bytes


def format_chunk(t: float, direction: str, data: bytes) -> str:
    return "{:.6f} {} {}\n".format(t, direction, data.hex(" ").upper())


class CaptureWriter:
    """Appends chunks to a capture file; safe to call from the reader and writer threads."""

    def __init__(self, path: str, *, port: str = "", baud: int = 0,
                 max_bytes: int = DEFAULT_MAX_BYTES,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.path = path
        self.max_bytes = max_bytes
        self._clock = clock
        self._start = clock()
        self._lock = threading.Lock()
        self._file: Optional[TextIO] = open(path, "w", encoding="ascii")
        self.written = 0
        #: True once the size cap stopped the capture.
        self.capped = False
        self._put("{} port={} baud={} started={}\n".format(
            MAGIC, port or "-", baud, datetime.datetime.now().isoformat(timespec="seconds")))

    def record(self, direction: str, data: bytes) -> None:
        """One chunk, stamped now."""
        if self._file is None or not data:
            return
        line = format_chunk(self._clock() - self._start, direction, data)
        with self._lock:
            if self.written + len(line) > self.max_bytes:
                if not self.capped:
                    self.capped = True
                    self._put(CAP_REACHED.format(self.max_bytes) + "\n")
                return
            self._put(line)

    def _put(self, line: str) -> None:
        if self._file is not None:
            self._file.write(line)
            self._file.flush()
            self.written += len(line)

    def close(self) -> None:
        with self._lock:
            if self._file is not None:
                self._file.close()
                self._file = None


def parse_line(line: str, number: int) -> Optional[Chunk]:
    """A chunk, or None for a comment or a blank line."""
    text = line.strip()
    if not text or text.startswith("#"):
        return None
    parts = text.split(" ", 2)
    try:
        t = float(parts[0])
        direction = parts[1]
        data = bytes.fromhex(parts[2] if len(parts) > 2 else "")
    except (IndexError, ValueError) as err:
        raise CaptureError("line {}: not 'TIME DIRECTION HEX': {!r}".format(
            number, text[:60])) from err
    if direction not in DIRECTIONS:
        raise CaptureError("line {}: direction must be < or >, got {!r}".format(
            number, direction))
    return Chunk(t, direction, data)


def read_capture(path: str) -> Iterator[Chunk]:
    """The chunks of a capture file, in file order; CaptureError if it is not one."""
    try:
        with open(path, encoding="ascii", errors="replace") as f:
            first = f.readline()
            if not first.startswith(MAGIC):
                raise CaptureError("{} is not a capture (its first line is not '{} ...')"
                                   .format(path, MAGIC))
            for number, line in enumerate(f, 2):
                chunk = parse_line(line, number)
                if chunk is not None:
                    yield chunk
    except OSError as err:
        raise CaptureError("cannot read {}: {}".format(path, err.strerror or err)) from err


def load_capture(path: str) -> List[Chunk]:
    return list(read_capture(path))
