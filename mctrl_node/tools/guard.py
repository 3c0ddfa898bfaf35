"""The one signal guard of the field tools: SIGINT, SIGTERM and SIGHUP (the terminal
closing) inside a ``with`` block end the run by the tool's own way out, never by
Python's default, so every way out ends in the stop frame. No ROS here.
"""
from __future__ import annotations

import signal
import threading
from typing import Any, Callable, List, Optional, Tuple

SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class SignalGuard:
    """Inside the block a signal sets ``event`` (the loops poll it) and, given ``raise_``,
    raises what it makes in the main thread (a blocking read of stdin included); the
    old handlers are back after it."""

    def __init__(self, raise_: Optional[Callable[[str], BaseException]] = None,
                 event: Optional[threading.Event] = None) -> None:
        self.event = event if event is not None else threading.Event()
        self._raise = raise_
        self._old: List[Tuple[int, Any]] = []

    def __enter__(self) -> "SignalGuard":
        self._old = [(sig, signal.getsignal(sig)) for sig in SIGNALS]
        for sig in SIGNALS:
            signal.signal(sig, self._on_signal)
        return self

    def _on_signal(self, signum: int, _frame: object) -> None:
        self.event.set()
        if self._raise is not None:
            raise self._raise("signal {}".format(signal.Signals(signum).name))

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._old:
            signal.signal(sig, old)
