"""The latest feedback as the field tools hold it: the frame, the count, the frame rate
and its age, filled by the link's reader thread. One holder for ``monitor``, ``drive``,
``stop``, ``capture`` and the panel. No ROS here.
"""
from __future__ import annotations

import collections
import sys
import threading
import time
from typing import Deque, Optional

from ..core import health, motion
from ..core import protocol as p
from ..core.link import LinkError, SerialLink, Tap
from ..core.settings import Settings
from .capture import feedback_text
from .cli import ToolError

#: Frames counted for the rate: the last second's, at any rate the controller sends.
RATE_WINDOW = 1.0
KEPT = 300


class LatestFeedback:
    """The latest frame and when the frames arrived; called by the reader thread."""

    def __init__(self) -> None:
        self.last: Optional[p.Feedback] = None
        self.count = 0
        self.event = threading.Event()
        self._times: Deque[float] = collections.deque(maxlen=KEPT)
        self._lock = threading.Lock()

    def __call__(self, fb: p.Feedback, t: float) -> None:
        with self._lock:
            self.last = fb
            self.count += 1
            self._times.append(t)
        self.event.set()

    def rate(self, now: Optional[float] = None) -> float:
        """Frames per second over the last ``RATE_WINDOW``."""
        now = time.monotonic() if now is None else now
        with self._lock:
            return float(sum(1 for t in self._times if now - t <= RATE_WINDOW))

    def heard_at(self) -> Optional[float]:
        with self._lock:
            return self._times[-1] if self._times else None

    def age(self, now: Optional[float] = None) -> float:
        """Seconds since the latest frame (inf before the first)."""
        heard = self.heard_at()
        now = time.monotonic() if now is None else now
        return float("inf") if heard is None else now - heard

    def fresh(self, settings: Settings, now: Optional[float] = None) -> bool:
        """The latest frame is current (``health.fresh`` by the settings' timeout)."""
        return health.fresh(self.heard_at(), time.monotonic() if now is None else now,
                            settings.feedback_timeout)


def open_link(port: str, baud: int, feed: LatestFeedback,
              tap: Optional[Tap] = None) -> SerialLink:
    """The port opened now (ToolError with the reason if it cannot be), not yet read."""
    link = SerialLink(port, baud, on_frame=feed, tap=tap)
    try:
        link.open_once()
    except LinkError as err:
        raise ToolError(str(err)) from None
    return link


def own_fault(link: SerialLink, writer_fault: str = "") -> str:
    """What a fault of a tool's own ended: ``internal fault in the serial reader: ...``
    (or the frame writer's); "" while there is none."""
    if link.fault:
        return "internal fault in the serial reader: " + link.fault
    return "internal fault in the frame writer: " + writer_fault if writer_fault else ""


def fault_exit(link: SerialLink, tool: str) -> int:
    """A tool's end after its reader faulted (the link sent the stop frame and shut):
    the error on stderr, exit status 1; 0 when there was no fault."""
    if not link.fault:
        return 0
    print("mctrl-tool {}: {} ({})".format(tool, own_fault(link), "stop frame sent"
                                          if link.close() else "STOP FRAME NOT SENT"),
          file=sys.stderr)
    return 1


def motion_reasons(feed: LatestFeedback, link: SerialLink, settings: Settings) -> str:
    """Why the chassis will not move, as far as the feedback tells (the tool commands
    nothing): ``can move`` or the reason keys."""
    inputs = motion.from_feedback(feed.last, link.connected, feed.fresh(settings),
                                  bumpers=(settings.front_bumper, settings.rear_bumper))
    return "motion: " + (" ".join(motion.assess(inputs).reasons) or "can move")


def status_line(feed: LatestFeedback, link: SerialLink, settings: Settings) -> str:
    """``monitor``'s line: every field, the rate, the link's counts, the motion."""
    fb, st = feed.last, link.parser.stats
    head = "no feedback yet" if fb is None else feedback_text(fb, head="")
    return "{} | {:.0f} fr/s | frames {} csum err {} len err {} skipped {} | {}".format(
        head, feed.rate(), st.frames, st.checksum_errors, st.length_errors, st.bytes_skipped,
        motion_reasons(feed, link, settings))
