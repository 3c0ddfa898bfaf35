"""What the recorded feedback says: rates, steady count speeds, step responses, and how
long a wheel ran on after an event. Pure functions of ``Sample`` lists; no I/O, no ROS.

Count speeds are least-squares slopes over many frames, so they are far finer than one
frame period; a time a wheel "ran on" is the counts it made after the event divided by
its steady speed before it (the time it would have taken at full speed), so it too does
not depend on when frames happened to arrive.
"""
from __future__ import annotations

from typing import List, NamedTuple, Optional, Sequence, Tuple

from ..core import protocol as p


class Sample(NamedTuple):
    """One feedback frame as read: arrival time (monotonic), counts LF RF LB RB. Ordered
    by time first, so a time-ordered list of them bisects by ``(t,)``."""

    t: float
    counts: Tuple[int, int, int, int]
    length_byte: int


#: A wheel is still when its count has not changed for this long (s).
STILL = 0.3


def rate(samples: Sequence[Sample]) -> float:
    """Feedback frames per second over the samples."""
    if len(samples) < 2 or samples[-1].t <= samples[0].t:
        return 0.0
    return (len(samples) - 1) / (samples[-1].t - samples[0].t)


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


def slopes(samples: Sequence[Sample]) -> Tuple[List[float], List[float], float]:
    """Per wheel the least-squares count speed (counts/s) and the count at ``t0`` (the
    first sample's time, counts since it), and ``t0``."""
    rows = unwrapped(samples)
    if len(rows) < 3:
        return [0.0] * 4, [0.0] * 4, rows[0][0] if rows else 0.0
    t0 = rows[0][0]
    ts = [t - t0 for t, _ in rows]
    mean_t = sum(ts) / len(ts)
    var = sum((t - mean_t) ** 2 for t in ts) or 1e-12
    speeds, offsets = [], []
    for w in range(4):
        cs = [c[w] for _, c in rows]
        mean_c = sum(cs) / len(cs)
        k = sum((t - mean_t) * (c - mean_c) for t, c in zip(ts, cs)) / var
        speeds.append(k)
        offsets.append(mean_c - k * mean_t)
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


def time_to(samples: Sequence[Sample], start: float, wheels: Sequence[int],
            fraction: float, steady: float) -> Optional[float]:
    """Seconds from ``start`` until the mean speed of ``wheels`` (counts/s, over each
    frame gap) first reaches ``fraction`` of ``steady``; None if it never does."""
    rows = unwrapped(samples)
    goal = abs(steady) * fraction
    for (t_a, a), (t_b, b) in zip(rows, rows[1:]):
        if t_b <= t_a:
            continue
        speed = sum(abs(b[w] - a[w]) for w in wheels) / len(wheels) / (t_b - t_a)
        if speed >= goal:
            return max(0.0, (t_a + t_b) / 2.0 - start)
    return None
