"""Warnings said at most once per period for their kind, however often they recur.

A command path that goes wrong (a bad address, disabled motors) says so at every message
it gets; the node logs each kind of warning once per ``WARN_PERIOD``.
"""
from __future__ import annotations

import threading
import time
from typing import Dict, List, Tuple

#: Seconds between two warnings of one kind.
WARN_PERIOD = 5.0
#: ``(key, text)``: one throttle per key.
Warning = Tuple[str, str]


class Throttle:
    """Lets each kind of warning through at most once per ``period`` seconds."""

    def __init__(self, period: float = WARN_PERIOD) -> None:
        self.period = period
        self._last: Dict[str, float] = {}
        self._lock = threading.Lock()

    def due(self, warnings: List[Warning]) -> List[str]:
        """The texts of ``warnings`` whose kind has not been said for a period."""
        if not warnings:
            return []          # the command path, nearly always: no clock, no lock
        now = time.monotonic()
        out = []
        with self._lock:
            for key, text in warnings:
                if now - self._last.get(key, float("-inf")) >= self.period:
                    self._last[key] = now
                    out.append(text)
        return out
