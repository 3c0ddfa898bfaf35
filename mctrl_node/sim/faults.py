"""Faults the emulated controller can inject into its feedback stream.

No I/O: ``shape`` turns one good feedback frame into what goes on the wire (spoiled, or
cut in pieces), and ``silent`` holds the feedback back altogether.
"""
from __future__ import annotations

import threading
from typing import List

from ..core import protocol

CORRUPTIONS = ("checksum", "length")
#: A length byte no firmware uses: frames carrying it are rejected for their length.
BAD_LENGTH_BYTE = 0x30
#: Where a split frame is cut, and the pause between its pieces, s.
SPLIT_POINTS = (5, 30)
SPLIT_PAUSE = 0.003


class Faults:
    """Fault switches of the emulator; safe to set from any thread."""

    def __init__(self) -> None:
        #: True: no feedback frames at all (the controller is silent).
        self.silent = False
        self._lock = threading.Lock()
        self._corrupt: List[str] = []
        self._split = 0

    def corrupt_next(self, count: int = 1, kind: str = "checksum") -> None:
        """Spoil the next ``count`` feedback frames: ``checksum`` or ``length``."""
        if kind not in CORRUPTIONS:
            raise ValueError("kind must be one of {}".format(", ".join(CORRUPTIONS)))
        with self._lock:
            self._corrupt.extend([kind] * count)

    def split_next(self, count: int = 1) -> None:
        """Send the next ``count`` feedback frames in three writes, pausing between."""
        with self._lock:
            self._split += count

    def shape(self, frame: bytes) -> List[bytes]:
        """The pieces to write for ``frame``, with the next pending faults applied."""
        with self._lock:
            kind = self._corrupt.pop(0) if self._corrupt else None
            split = self._split > 0
            if split:
                self._split -= 1
        out = bytearray(frame)
        if kind == "checksum":
            out[-1] ^= 0xFF
        elif kind == "length":
            out[2] = BAD_LENGTH_BYTE
            out[-1] = protocol.checksum(out[:-1])
        if not split:
            return [bytes(out)]
        cuts = (0,) + SPLIT_POINTS + (len(out),)
        return [bytes(out[a:b]) for a, b in zip(cuts, cuts[1:])]
