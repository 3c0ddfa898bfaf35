"""A capture's controller side, played back on the emulated port with its timing.

No ROS. ``Replay`` hands the emulator the ``<`` chunks of a capture when they are due
(scaled by ``speed``, repeated with ``loop``); the physics model is not consulted, so
the node and the tools see real traffic. ``compare`` sets the capture's ``>`` side
beside what the host sends now.
"""
from __future__ import annotations

import threading
from typing import List, Optional, Sequence, Tuple

from ..core import protocol
from ..core.capture import FROM_CONTROLLER, TO_CONTROLLER, CaptureError, Chunk


def commands_of(chunks: Sequence[Chunk]) -> List[protocol.Command]:
    """The control frames in the host -> controller chunks of a capture."""
    parser = protocol.CommandParser()
    out: List[protocol.Command] = []
    for c in chunks:
        if c.direction == TO_CONTROLLER:
            out += parser.feed(c.data)
    return out


class Replay:
    """Due times and bytes of a capture's controller -> host side."""

    def __init__(self, chunks: Sequence[Chunk], speed: float = 1.0, loop: bool = False) -> None:
        if speed <= 0:
            raise ValueError("speed must be > 0")
        self.chunks = [c for c in chunks if c.direction == FROM_CONTROLLER]
        if not self.chunks:
            raise CaptureError("the capture has no controller -> host bytes to replay")
        self.host_commands = commands_of(chunks)
        self.speed = speed
        self.loop = loop
        self.rounds = 0
        self.sent = 0
        #: Set when the last chunk went out (never with loop).
        self.done = threading.Event()
        self._origin = self.chunks[0].time
        span = self.chunks[-1].time - self._origin
        self._round = span + span / max(len(self.chunks) - 1, 1)   # one interval between
        self._t0: Optional[float] = None
        self._next = 0

    def start(self, now: float) -> None:
        """Play from the first chunk, starting at ``now``."""
        self._next = 0
        self._t0 = now

    @property
    def started(self) -> bool:
        return self._t0 is not None

    def next_due(self) -> Optional[float]:
        """When the next chunk is due, or None (not started, or finished)."""
        if self._t0 is None or self._next >= len(self.chunks):
            return None
        return self._t0 + (self.chunks[self._next].time - self._origin) / self.speed

    def take(self, now: float) -> List[bytes]:
        """The chunks due by ``now``, in order."""
        out: List[bytes] = []
        due = self.next_due()
        while due is not None and due <= now:
            out.append(self.chunks[self._next].data)
            self._next += 1
            if self._next == len(self.chunks):
                self._end_round()
            due = self.next_due()
        self.sent += len(out)
        return out

    def _end_round(self) -> None:
        self.rounds += 1
        if self.loop and self._t0 is not None:
            self._t0 += self._round / self.speed
            self._next = 0
        else:
            self.done.set()


def collapse(commands: Sequence[protocol.Command]) -> List[Tuple[int, int, int, int]]:
    """Commands as (left state, left RPM, right state, right RPM), repeats merged: what
    was asked, whatever the keepalive rate."""
    out: List[Tuple[int, int, int, int]] = []
    for c in commands:
        key = (c.left_state, c.left_rpm, c.right_state, c.right_rpm)
        if not out or out[-1] != key:
            out.append(key)
    return out


def compare(captured: Sequence[protocol.Command], now: Sequence[protocol.Command]) -> str:
    """One paragraph: the capture's host side against what the host sent in this run."""
    a, b = collapse(captured), collapse(now)
    head = "host -> controller: {} frames in the capture, {} in this run".format(
        len(captured), len(now))
    if a == b:
        return head + "; the same sequence of {} distinct commands".format(len(a))
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return head + "; they differ at distinct command {}: capture L {:+d} R {:+d}, " \
                "this run L {:+d} R {:+d}".format(i + 1, x[1], x[3], y[1], y[3])
    return head + "; this run's {} distinct commands and the capture's {} agree as far as " \
        "both go".format(len(b), len(a))
