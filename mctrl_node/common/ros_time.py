"""A moment of ``time.monotonic()`` on the node's ROS clock, whatever that clock is.

ROS-free. The stamps are when the controller sent each frame, a little before the frame
was read. Each frame read takes a reading of both clocks, one right after the other
(not the link's read time: the process may be held up between the two); a frame's
moment is placed between the readings around it. So under sim time the stamp is the
ROS clock at that moment (a clock standing still stamps its time), and on wall time it
is the wall time then.
"""
from __future__ import annotations

import collections
import time
from typing import Callable, Deque, Tuple

from ..core.frame_clock import MIN_STEP

#: Readings kept: more than a burst of frames read late spans.
KEPT = 64
#: Readings closer than this to the last one are not taken (a burst's frames), s.
APART = 0.001
NS = 1_000_000_000
#: On the wall clock, stamps strictly increasing frames get: a later moment's stamp no
#: more than JITTER ns below the last, or less than STEP_NS above it (the wall and
#: monotonic clocks are read one after the other), is put STEP_NS after it: the frame
#: clock's own step between two stamps (``frame_clock.MIN_STEP``, still apart as float
#: seconds); further below, the wall clock was set back.
JITTER = 1_000_000
STEP_NS = int(round(MIN_STEP * NS))


class RosTime:
    """``at(t)``: the ROS clock's nanoseconds at monotonic ``t``, from the readings that
    ``read()`` takes."""

    def __init__(self, now_ns: Callable[[], int],
                 monotonic: Callable[[], float] = time.monotonic,
                 wall: Callable[[], bool] = lambda: False,
                 wall_ns: Callable[[], int] = time.time_ns) -> None:
        self._now_ns = now_ns
        self._monotonic = monotonic
        self._wall, self._wall_ns = wall, wall_ns
        self._last = 0
        self._readings: Deque[Tuple[float, int]] = collections.deque(maxlen=KEPT)

    def now_at(self, t: float) -> int:
        """Both clocks read now, then the ROS clock at monotonic ``t`` (at or before
        now). On the wall clock (``wall()``: no sim time) that is the wall time less how
        long ago ``t`` was: no readings kept, the cost of two clock reads a frame."""
        if self._wall():
            mono = self._monotonic()
            ns = self._wall_ns() - int((mono - t) * NS)
            if self._last - JITTER < ns < self._last + STEP_NS:
                ns = self._last + STEP_NS     # the two clocks' reads jittered
            self._last = ns
            return ns
        self.read()
        return self.at(t)

    def read(self) -> None:
        """Both clocks now, one right after the other (not again within ``APART``)."""
        mono = self._monotonic()
        if not self._readings or mono - self._readings[-1][0] >= APART:
            self._readings.append((mono, self._now_ns()))

    def at(self, t: float) -> int:
        """The ROS clock at monotonic ``t`` (at or before the last reading)."""
        readings = self._readings
        later = readings[-1]
        for earlier in reversed(readings):
            if earlier[0] <= t:
                span = later[0] - earlier[0]
                if span <= 0.0:
                    return earlier[1]
                share = (t - earlier[0]) / span
                return earlier[1] + int(round((later[1] - earlier[1]) * share))
            later = earlier
        return readings[0][1] - int(round((readings[0][0] - t) * NS))  # before all: wall rate
