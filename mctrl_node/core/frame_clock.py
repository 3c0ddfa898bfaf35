"""When the controller sent each feedback frame, found from when the frames arrived.

No ROS. The controller sends on its own timer; a frame is never read before it was
sent, and behind a USB adapter (its latency timer) or a busy host it is read late, and
in bursts. So the arrival times lie on or above the line of the controller's timer:
the lower hull of (frame number, arrival) is that line's best estimate, and its edge
across the middle of a window of frames is what the line is taken to be. The same
geometry tells ``tools.measure`` which frames arrived late (``on_time``).

``FrameClock`` tracks the line (period and phase, both clocks' drift) frame by frame:
each frame is stamped with its point on the line less nothing for the wire (the stamp
is when the controller began to send it: its counts were read then). Until the line
is known (the first ``LEARN`` seconds, after a reconnect or a change of rate) frames
are stamped when they were read. A frame lost (a bad checksum, a dropped byte) shows
as every later frame late by a whole period: the numbering is moved on.
"""
from __future__ import annotations

import collections
from typing import Deque, List, NamedTuple, Optional, Sequence, Tuple

Point = Tuple[float, float]

#: Frames read for this long before the line is trusted, s.
LEARN = 2.0
#: While learning, a line is tried this often, s (each try costs what 400 frames' stamps
#: do at 200 Hz: tried every frame, it was most of the node's CPU after a rate change).
LEARN_STEP = 0.25
#: The line is fitted again from this many frames' worth of time, s.
WINDOW = 5.0
#: ... this often, s: the clocks drift by parts per million, and a refit costs what
#: the window's frames' stamps do.
REFIT = 2.0
#: The line goes through the lowest of the frames of this last stretch, s.
PHASE_WINDOW = 4.0
#: A fitted period this far (share) from the one in use: the controller's rate changed
#: (20 to 50 Hz, say). Closer is the same rate better measured: a second's frames behind
#: a 16 ms latency timer give the period to a few per cent at 20 Hz.
RATE_CHANGED = 0.1
#: Reads whose lateness is looked at for a lost frame: the least late frame of each
#: (its last) must be more than half a period late for the numbering to move on. Reads,
#: not frames: a host held up 0.15 s reads 30 frames at once at 200 Hz, each late.
LOSS_WINDOW = 20
#: How many frames' lateness the diagnostics' figures are taken over.
LATENESS_KEPT = 200
#: Times the chord's two lowest points are chosen again along the chord found before.
CHORD_ROUNDS = 3
#: Stamps stay strictly increasing by at least this much, s.
MIN_STEP = 1e-6


def hull(points: Sequence[Point], upper: bool) -> List[Point]:
    """The upper (or lower) convex hull of ``points`` (sorted by their first value)."""
    sign = 1.0 if upper else -1.0
    out: List[Point] = []
    for pt in points:
        while len(out) >= 2 and sign * ((out[-1][0] - out[-2][0]) * (pt[1] - out[-2][1])
                                        - (out[-1][1] - out[-2][1]) * (pt[0] - out[-2][0])) >= 0:
            out.pop()
        out.append(pt)
    return out


def middle_edge(points: Sequence[Point], upper: bool) -> Optional[Tuple[float, float]]:
    """The hull edge across the middle of ``points``: (slope, value at x = 0); None
    when the points do not span two x values."""
    h = hull(points, upper)
    mid = (points[0][0] + points[-1][0]) / 2.0
    edge = next(((a, b) for a, b in zip(h, h[1:]) if b[0] >= mid), None)
    if edge is None or edge[1][0] <= edge[0][0]:
        return None
    (xa, ya), (xb, yb) = edge
    slope = (yb - ya) / (xb - xa)
    return slope, ya - slope * xa


def on_time(points: Sequence[Point], late: float, quantum: float) -> List[bool]:
    """Which points (arrival time, a quantity that grows steadily with the sender's
    time) arrived on time: none arrived early, so every one lies on or below the upper
    hull's edge across the middle; one more than ``late`` s of growth (and ``quantum``,
    what the quantity's whole numbers hide) below it arrived late."""
    edge = middle_edge(points, upper=True)
    if edge is None:
        return [True] * len(points)
    slope, at0 = edge
    room = abs(slope) * late + quantum
    return [at0 + slope * t - y <= room for t, y in points]


def long_chord(points: Sequence[Point], near: Optional[float] = None) -> Optional[float]:
    """The slope of the line under ``points`` (frame number, arrival) over the longest
    baseline: through the lowest point of each half of them, the lowest judged along
    ``near`` (by default the hull's edge across the middle); None when there is no
    such edge or too few points."""
    if near is None:
        edge = middle_edge(points, upper=False)
        if edge is None or edge[0] <= 0.0:
            return None
        near = edge[0]
    slope, half = near, len(points) // 2
    if half == 0:
        return None
    for _ in range(CHORD_ROUNDS):
        a = min(points[:half], key=lambda pt: pt[1] - slope * pt[0])
        b = min(points[half:], key=lambda pt: pt[1] - slope * pt[0])
        if b[0] <= a[0]:
            break
        slope = (b[1] - a[1]) / (b[0] - a[0])
    return slope


class Stamp(NamedTuple):
    """A frame's time (monotonic s) and whether it is the line's (not the read time)."""

    t: float
    from_line: bool


class FrameClock:
    """The controller's timer, tracked from the arrivals; ``stamp(read_at)`` per frame,
    in the order the frames were read."""

    def __init__(self, wire_time: float = 0.0) -> None:
        #: How long a frame takes on the wire at the baud: its last byte is read no
        #: earlier than that after it was sent.
        self.wire_time = wire_time
        self.lateness: Deque[float] = collections.deque(maxlen=LATENESS_KEPT)
        self.restarts = 0
        self.renumbered = 0
        self.reset()

    def reset(self) -> None:
        """Learn the line again (a reconnect): read times until it is known."""
        self.period: Optional[float] = None
        self.phase = 0.0
        self._k = -1
        self._points: Deque[Point] = collections.deque()
        self._recent: Deque[float] = collections.deque(maxlen=LOSS_WINDOW)
        self._read_at = float("nan")
        self._fitted_at = 0.0
        self._last = float("-inf")

    @property
    def known(self) -> bool:
        return self.period is not None

    def stamp(self, read_at: float) -> Stamp:
        """The time the controller sent the frame read at ``read_at``."""
        self._k = k = self._k + 1
        sent_by = read_at - self.wire_time        # the latest it can have been sent
        points = self._points
        points.append((k, sent_by))
        while sent_by - points[0][1] > WINDOW:
            points.popleft()
        period = self.period
        if period is None:
            self._learn(sent_by)
            return self._strictly(read_at, False)
        line = self.phase + k * period
        if line > sent_by:                         # never early: the line is too late
            self.phase -= line - sent_by
            line = sent_by
        late = sent_by - line
        self.lateness.append(late)
        recent = self._recent
        if read_at == self._read_at:    # the same read: its last frame is the least late
            recent[-1] = late
        else:
            recent.append(late)
            self._read_at = read_at
        half = period / 2.0             # min() only when this frame could be one of them
        if late > half and len(recent) == LOSS_WINDOW and min(recent) > half:
            self._renumber(int(round(min(recent) / period)))
            line = self.phase + self._k * period
        if sent_by - self._fitted_at >= REFIT:
            self._fit(sent_by)
        return self._strictly(line, True)

    def _strictly(self, t: float, from_line: bool) -> Stamp:
        last = self._last + MIN_STEP
        self._last = t = t if t > last else last
        return Stamp(t, from_line)

    def _renumber(self, lost: int) -> None:
        """``lost`` frames were never read: every frame since is that much later."""
        self.renumbered += lost
        self._k += lost
        self._points = collections.deque((k + lost, t) for k, t in self._points
                                         if k > self._k - lost - LOSS_WINDOW)
        self._recent.clear()
        self._read_at = float("nan")     # the next frame starts a read of its own

    def _learn(self, now: float) -> None:
        """The line from the last ``LEARN`` s of frames, once it holds over all of them:
        frames that were queued in the port before it was opened (or a reader catching
        up after a reconnect) arrive late at the start of the stretch, so a line fitted
        across them does not touch its first third; the stretch moves on until it does."""
        points = self._points
        while len(points) > 1 and now - points[1][1] >= LEARN:
            points.popleft()
        if now - points[0][1] < LEARN or now - self._fitted_at < LEARN_STEP:
            return
        self._fitted_at = now
        period = long_chord(list(points))
        if period is None:
            return
        # every frame of the stretch was read: their mean gap is the period, give or
        # take a burst at either end (a line through a drain, or through a few low
        # points of reads in bursts, is far from it)
        mean = (points[-1][1] - points[0][1]) / (points[-1][0] - points[0][0])
        if abs(period - mean) > RATE_CHANGED * mean:
            return
        line = [(t, t - period * k) for k, t in points]     # (arrival, its line's phase)
        phase = min(at0 for _, at0 in line)
        first = min(at0 for t, at0 in line if t <= points[0][1] + LEARN / 3.0)
        last = min(at0 for t, at0 in line if t >= now - LEARN / 3.0)
        if max(first, last) - phase <= period / 2.0:
            # through the lowest of the last third: where the next frames are
            self.period, self.phase = period, last

    def _fit(self, now: float) -> None:
        """The line again from the window's frames; a changed rate starts learning."""
        self._fitted_at = now
        points = list(self._points)
        period = long_chord(points, self.period)    # no hull: the line is near
        if period is None:
            return
        # through the lowest of the last frames: a slope a little off moves the line
        # least where the next frames are
        phase = min(t - period * k for k, t in points if t >= now - PHASE_WINDOW)
        if self.period is not None and abs(period - self.period) > RATE_CHANGED * self.period:
            self.restarts += 1
            self.reset()
            return
        self.period, self.phase = period, phase

    def lateness_ms(self) -> Tuple[float, float]:
        """The reader's lateness (arrival less the line and the wire) over the last
        frames: (median, max) in ms; (0, 0) before the line is known."""
        values = sorted(self.lateness)
        if not values:
            return 0.0, 0.0
        return values[len(values) // 2] * 1000.0, values[-1] * 1000.0
