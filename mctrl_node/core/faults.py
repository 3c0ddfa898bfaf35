"""Faults of the program's own: an exception where none was expected, in one of its
threads or callbacks.

No ROS here. Each thread's loop (the link's reader, the keepalive writer, the
diagnostics tick) and each command callback runs its step under ``FaultWatch.guard``:
an exception is caught there, its traceback logged once (a fault that comes back is
said again at most every ``REPEAT_PERIOD``, with its count), the frame, tick or command
it hit is dropped, and the thread goes on. A fault that comes back is lasting, by the
rule ``LASTING_COUNT`` faults in one place within ``LASTING_WINDOW`` seconds: then the
owner's ``on_lasting`` is called, once, and it ends the node (docs/safety.md). The
catch is broad on purpose: it is the last guard, and names what it caught.
"""
from __future__ import annotations

import collections
import threading
import time
import traceback
from types import TracebackType
from typing import Callable, Deque, Dict, Optional, Type

#: A fault that comes back this many times in one place is lasting ...
LASTING_COUNT = 3
#: ... when they all fall within this many seconds.
LASTING_WINDOW = 5.0
#: A fault already said is said again (with the count) at most this often, s.
REPEAT_PERIOD = 10.0

Clock = Callable[[], float]


def one_line(err: BaseException) -> str:
    """The error as the last line of its traceback says it: ``Type: message``."""
    return traceback.format_exception_only(type(err), err)[-1].strip()


class FaultWatch:
    """Counts the faults of a program's threads and decides when one is lasting.

    ``error`` logs a line (a traceback's lines included); ``on_lasting(where, line)``
    is called once, from the thread whose fault made it lasting. Safe from any thread.
    """

    def __init__(self, error: Callable[[str], None],
                 on_lasting: Callable[[str, str], None] = lambda where, line: None,
                 clock: Clock = time.monotonic) -> None:
        self._error = error
        self.on_lasting = on_lasting
        self._clock = clock
        self._lock = threading.Lock()
        self._times: Dict[str, Deque[float]] = {}
        self._said: Dict[str, float] = {}
        self._guards: Dict[str, Guard] = {}
        #: Every fault caught so far.
        self.count = 0
        #: The latest fault: ``where: Type: message``, "" before the first.
        self.last = ""
        #: The lasting fault's ``where: Type: message``, "" while there is none.
        self.lasting = ""

    def caught(self, where: str, err: BaseException) -> None:
        """A fault in ``where`` (a thread's or a callback's name): count it, say it,
        and call ``on_lasting`` when it makes ``where``'s faults lasting."""
        now = self._clock()
        line = one_line(err)
        with self._lock:
            self.count += 1
            self.last = "{}: {}".format(where, line)
            times = self._times.setdefault(where, collections.deque(maxlen=LASTING_COUNT))
            times.append(now)
            lasting = not self.lasting and len(times) == LASTING_COUNT and \
                now - times[0] <= LASTING_WINDOW
            if lasting:
                self.lasting = self.last
            said = self._said.get(where)
            say = said is None or now - said >= REPEAT_PERIOD
            if say:
                self._said[where] = now
            count = self.count
        if said is None:
            self._error("internal fault in {} (dropped; the node goes on): {}\n{}".format(
                where, line, "".join(traceback.format_exception(type(err), err,
                                                                err.__traceback__)).rstrip()))
        elif say:
            self._error("internal fault in {} again ({} faults in all): {}".format(
                where, count, line))
        if lasting:
            self.on_lasting(where, line)

    def guard(self, where: str) -> "Guard":
        """A context manager that catches any exception of its block as a fault (one per
        place, made once: the command callbacks take one per message)."""
        guard = self._guards.get(where)
        if guard is None:
            guard = self._guards[where] = Guard(self, where)
        return guard


class Guard:
    """``with watch.guard(where):``: the block's exception, if any, is a fault of
    ``where``, caught and counted; what follows the block runs as usual."""

    __slots__ = ("_watch", "_where")

    def __init__(self, watch: FaultWatch, where: str) -> None:
        self._watch = watch
        self._where = where

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: Optional[Type[BaseException]], err: Optional[BaseException],
                 tb: Optional[TracebackType]) -> bool:
        if err is None or not isinstance(err, Exception):
            return False        # no fault; or an exit (KeyboardInterrupt, SystemExit)
        self._watch.caught(self._where, err)
        return True
