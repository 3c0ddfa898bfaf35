"""What the recorded feedback says: rates, steady count speeds, step responses, and how
long a wheel ran on after an event. Pure functions of ``Sample`` lists; no I/O, no ROS.

Count speeds are least-squares slopes over many frames, so they are far finer than one
frame period. A frame's time is when it arrived, never before its counts were made: a
busy machine that reads frames late, or a burst of them at once, would bend a plain fit
by percents over a second, so the fit leaves out every frame that arrived later than the
earliest-arriving ones say it could have (``prompt``). A time a wheel "ran on" is the
counts it made after the event divided by its steady speed before it (the time it would
have taken at full speed), so it too does not depend on when frames happened to arrive.
"""
from __future__ import annotations

from typing import List, NamedTuple, Optional, Sequence, Tuple

import numpy

from ..core import protocol as p
from ..core.frame_clock import on_time


class Sample(NamedTuple):
    """One feedback frame as read: arrival time (monotonic), counts LF RF LB RB. Ordered
    by time first, so a time-ordered list of them bisects by ``(t,)``."""

    t: float
    counts: Tuple[int, int, int, int]
    length_byte: int


#: A wheel is still when its count has not changed for this long (s).
STILL = 0.3


def rate(samples: Sequence[Sample]) -> float:
    """Feedback frames per second over the samples (a least-squares fit of the frame
    count over the frames that arrived on time, as ``prompt``)."""
    if len(samples) < 2 or samples[-1].t <= samples[0].t:
        return 0.0
    points = [(s.t - samples[0].t, float(i)) for i, s in enumerate(samples)]
    # at least its hull edge's two ends
    kept = [pt for pt, ok in zip(points, on_time(points, LATE, 0.0)) if ok]
    design = numpy.array([(t, 1.0) for t, _ in kept])
    (slope, _), *_ = numpy.linalg.lstsq(design, numpy.array([n for _, n in kept]), rcond=None)
    return float(slope)


def unwrapped(samples: Sequence[Sample]) -> List[Tuple[float, List[int]]]:
    """(t, counts since the first sample) per sample: the wrap at 2^32 removed."""
    if not samples:
        return []
    out = [(samples[0].t, [0, 0, 0, 0])]
    for prev, s in zip(samples, samples[1:]):
        last = out[-1][1]
        out.append((s.t, [c + p.encoder_delta(n, o)
                          for c, n, o in zip(last, s.counts, prev.counts)]))
    return out


#: A frame that arrived more than this after the earliest-arriving frames say it could
#: have (s) was held up on its way: the fits leave it out. Well above a tty's jitter.
LATE = 0.01
#: Counts a frame may lack against the earliest-arriving ones for its wheels' counts
#: being whole numbers: one per wheel.
QUANTUM = 4


def _fit(rows: Sequence[Tuple[float, List[int]]]) -> Tuple[List[float], List[float]]:
    """Per wheel the least-squares count speed and the count at ``t = 0``: one
    least-squares solve of the line for all four wheels."""
    t = numpy.array([r[0] for r in rows], dtype=float)
    counts = numpy.array([r[1] for r in rows], dtype=float)
    design = numpy.column_stack((t, numpy.ones_like(t)))
    (speed, offset), *_ = numpy.linalg.lstsq(design, counts, rcond=None)
    return [float(k) for k in speed], [float(b) for b in offset]


def prompt(rows: Sequence[Tuple[float, List[int]]]) -> List[Tuple[float, List[int]]]:
    """The rows (``unwrapped``'s, at a steady speed) whose frames were not held up on
    their way: judged by the travel, the counts summed along each wheel's direction."""
    signs = [1 if k > 0 else -1 for k in _fit(rows)[0]]
    points = [(t, float(sum(s * x for s, x in zip(signs, c)))) for t, c in rows]
    return [row for row, ok in zip(rows, on_time(points, LATE, QUANTUM)) if ok]


def slopes(samples: Sequence[Sample]) -> Tuple[List[float], List[float], float]:
    """Per wheel the least-squares count speed (counts/s) over the frames that arrived
    on time (``prompt``) and the count at ``t0`` (the first sample's time, counts since
    it), and ``t0``."""
    rows = unwrapped(samples)
    if len(rows) < 3:
        return [0.0] * 4, [0.0] * 4, rows[0][0] if rows else 0.0
    t0 = rows[0][0]
    speeds, offsets = _fit(prompt([(t - t0, c) for t, c in rows]))
    return speeds, offsets, t0


def travel(samples: Sequence[Sample]) -> List[int]:
    """Counts each wheel made from the first sample to the last."""
    rows = unwrapped(samples)
    return rows[-1][1] if rows else [0, 0, 0, 0]


def still_since(samples: Sequence[Sample], now: float, still: float = STILL) -> bool:
    """True when no count changed in the last ``still`` s (and frames came meanwhile)."""
    recent = [s for s in samples if s.t >= now - still]
    return len(recent) >= 2 and all(s.counts == recent[0].counts for s in recent) and \
        recent[0].t - (now - still) < still / 2


def run_on(before: Sequence[Sample], after: Sequence[Sample], event: float,
           wheels: Sequence[int]) -> Optional[float]:
    """How long the ``wheels`` would have run at their steady speed (from ``before``)
    to make the counts they made after ``event`` until they were still (``after``, which
    starts with the last sample of ``before``); None if they were not turning."""
    speeds, offsets, t0 = slopes(before)
    ends = travel(list(before[-1:]) + list(after))
    base = unwrapped(before)[-1][1]
    out = []
    for w in wheels:
        if abs(speeds[w]) < 1.0:
            return None
        at_event = offsets[w] + speeds[w] * (event - t0)
        out.append((base[w] + ends[w] - at_event) / speeds[w])
    return sum(out) / len(out)


def speeds(samples: Sequence[Sample], start: float, wheels: Sequence[int]
           ) -> List[Tuple[float, float]]:
    """The mean speed of ``wheels`` over each frame gap (counts/s), at the gap's middle
    in seconds from ``start``."""
    rows = unwrapped(samples)
    out = []
    for (t_a, a), (t_b, b) in zip(rows, rows[1:]):
        if t_b > t_a:
            speed = sum(abs(b[w] - a[w]) for w in wheels) / len(wheels) / (t_b - t_a)
            out.append(((t_a + t_b) / 2.0 - start, speed))
    return out


def time_to(samples: Sequence[Sample], start: float, wheels: Sequence[int],
            fraction: float, steady: float) -> Optional[float]:
    """Seconds from ``start`` until the mean speed of ``wheels`` (counts/s, over each
    frame gap) first reaches ``fraction`` of ``steady``; None if it never does."""
    goal = abs(steady) * fraction
    for t, speed in speeds(samples, start, wheels):
        if speed >= goal:
            return max(0.0, t)
    return None
