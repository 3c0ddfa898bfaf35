"""The frame clock against arrivals made from a truth of their own: a controller timer
with its own drift, a USB adapter's latency timer, a host held up and reading in
bursts, a start behind a port that already holds frames, a lost frame, a changed rate."""
from __future__ import annotations

import math
import random
from typing import List, NamedTuple, Sequence, Tuple

import pytest

from mctrl_node.core.frame_clock import LEARN, LOSS_WINDOW, WINDOW, FrameClock

#: 14 bytes at 115200 baud, 10 bits a byte.
WIRE = 14 * 10 / 115200.0


class Line(NamedTuple):
    """How the arrivals are made: the controller sends every ``period`` s (from ``start``)
    for ``seconds``; the adapter hands bytes over on its ``latency`` s ticks; the host
    is held ``hold`` s once a second, and opens the port ``opened`` s after the first
    frame (the frames before wait in the port); each read takes ``busy`` s a frame."""

    period: float = 0.05
    latency: float = 0.016
    hold: float = 0.15
    opened: float = 0.0
    busy: float = 0.0005
    seconds: float = 12.0
    start: float = 1000.003


def sent_times(line: Line) -> List[float]:
    n = int(line.seconds / line.period)
    return [line.start + k * line.period for k in range(n)]


def arrivals(line: Line, sent: Sequence[float], seed: int = 0) -> List[float]:
    """When the host reads each frame: handed over on the adapter's next tick after its
    last byte, read once the host is free (not held, done with the read before), all
    frames there by then in one read."""
    rng = random.Random(seed)
    ready = [math.ceil((s + WIRE) / line.latency) * line.latency if line.latency
             else s + WIRE for s in sent]
    opened = sent[0] + line.opened
    out: List[float] = []
    free = opened
    i = 0
    while i < len(ready):
        at = max(ready[i], free)
        if line.hold and (at - line.start) % 1.0 > 1.0 - line.hold:
            at += 1.0 - (at - line.start) % 1.0          # held: read when let go
        batch = [j for j in range(i, len(ready)) if ready[j] <= at]
        out.extend([at] * len(batch))
        free = at + line.busy * len(batch) + rng.uniform(0.0, 0.0005)
        i += len(batch)
    return out


def stamps(clock: FrameClock, reads: Sequence[float]) -> List[Tuple[float, bool]]:
    return [tuple(clock.stamp(r)) for r in reads]   # type: ignore[misc]


#: The frames judged are those sent this long after the first stamped from the line (s):
#: the stamps caught up with the last read time (they stay strictly increasing).
SETTLED = 1.0
#: The stamps' spread (p1 to p99) and median's distance from the truth, s: the issue's.
SPREAD, MEDIAN = 0.004, 0.008


def errors(sent: Sequence[float], stamped: Sequence[Tuple[float, bool]],
           settled: float = SETTLED) -> List[float]:
    """Stamp less the true send time, of the frames stamped from the line ``settled`` s
    after the first was."""
    first = next(s for s, (_, from_line) in zip(sent, stamped) if from_line)
    return [t - s for s, (t, from_line) in zip(sent, stamped)
            if from_line and s >= first + settled]


def within_bounds(errs: Sequence[float]) -> bool:
    lo, mid, hi = spread(errs)
    return hi - lo <= SPREAD and abs(mid) <= MEDIAN


def spread(values: Sequence[float]) -> Tuple[float, float, float]:
    v = sorted(values)
    return v[len(v) // 100], v[len(v) // 2], v[-1 - len(v) // 100]


@pytest.mark.parametrize("line", [
    Line(), Line(period=0.01), Line(period=0.005), Line(period=0.02, hold=0.0),
    Line(latency=0.0, hold=0.0), Line(period=0.05 * (1 + 80e-6)),
], ids=["20Hz", "100Hz", "200Hz", "50Hz-no-hold", "direct", "80ppm"])
def test_the_stamps_are_the_controllers_time_behind_an_adapter_and_a_held_host(line) -> None:
    sent = sent_times(line)
    reads = arrivals(line, sent)
    clock = FrameClock(WIRE)
    stamped = stamps(clock, reads)
    errs = errors(sent, stamped)
    assert within_bounds(errs), spread(errs)
    assert clock.renumbered == 0 and clock.restarts == 0  # a held host's burst lost nothing
    # the read time was far worse: the test can tell
    late = spread([r - s for s, r in zip(sent, reads)])
    assert late[2] - late[0] > 0.01 or not line.hold
    assert all(b[0] > a[0] for a, b in zip(stamped, stamped[1:]))


@pytest.mark.parametrize("opened", [0.5, 2.0, 4.0, 7.0])
def test_a_start_behind_a_port_full_of_frames_learns_the_true_timer(opened) -> None:
    line = Line(opened=opened, busy=0.004, seconds=opened + 12.0)
    sent = sent_times(line)
    reads = arrivals(line, sent)
    clock = FrameClock(WIRE)
    stamped = stamps(clock, reads)
    assert clock.period == pytest.approx(line.period, rel=1e-3)
    errs = errors(sent, stamped)
    assert len(errs) > (12.0 - LEARN - SETTLED - 1.5) / line.period    # soon known
    # the first line, from the two seconds after seconds of frames drained, is off by
    # parts per thousand (6 ms a second at worst, measured); its first refits mend it
    assert min(errs) > -0.008 and max(errs) < 0.008, spread(errs)
    assert within_bounds(errors(sent, stamped, 2.0 * SETTLED)), spread(errs)
    assert clock.restarts == 0


def test_until_the_line_is_known_frames_are_stamped_when_read() -> None:
    line = Line()
    sent = sent_times(line)
    reads = arrivals(line, sent)
    stamped = stamps(FrameClock(WIRE), reads)
    first = [i for i, (_, from_line) in enumerate(stamped) if from_line][0]
    assert LEARN <= reads[first] - reads[0] <= LEARN + 1.5
    # a burst read at once: a microsecond apart, to stay strictly increasing
    assert all(0.0 <= t - r < 1e-4 for (t, _), r in zip(stamped[:first], reads))


def test_a_lost_frame_moves_the_numbering_on() -> None:
    line = Line()
    sent = sent_times(line)
    reads = arrivals(line, sent)
    lost = len(sent) // 2
    clock = FrameClock(WIRE)
    stamped = stamps(clock, reads[:lost] + reads[lost + 1:])
    assert clock.renumbered == 1
    kept = sent[:lost] + sent[lost + 1:]
    # stamped a period early until LOSS_WINDOW frames were all late: then right again
    after = [t - s for i, (s, (t, _)) in enumerate(zip(kept, stamped))
             if i > lost + LOSS_WINDOW or i < lost]
    assert within_bounds(after[len(after) // 4:]), spread(after)


def test_a_changed_rate_is_learnt_again() -> None:
    a, b = Line(seconds=6.0), Line(period=0.02, seconds=8.0, start=1006.013)
    sent = sent_times(a) + sent_times(b)
    reads = arrivals(a, sent_times(a)) + arrivals(b, sent_times(b), seed=1)
    clock = FrameClock(WIRE)
    stamped = stamps(clock, reads)
    assert clock.restarts >= 1 and clock.period == pytest.approx(0.02, rel=1e-3)
    tail = [t - s for s, (t, from_line) in zip(sent, stamped)
            if from_line and s > b.start + 4.0]
    assert within_bounds(tail), spread(tail)


def test_a_host_stopped_longer_than_the_window_goes_on_stamping() -> None:
    line = Line(hold=0.0)
    sent = sent_times(line)
    reads = arrivals(line, sent)
    clock = FrameClock(WIRE)
    stamps(clock, reads)
    after = [r + WINDOW + 3.0 for r in reads[-5:]]      # suspended, then all at once
    later = stamps(clock, after + [after[-1] + line.period * k for k in range(1, 60)])
    assert all(b[0] > a[0] for a, b in zip(later, later[1:]))


def test_a_frame_lost_in_a_burst_moves_the_numbering_on_inside_the_burst() -> None:
    line = Line(period=0.005, hold=0.0)        # three frames a 16 ms read
    sent = sent_times(line)
    reads = arrivals(line, sent)
    lost = len(sent) // 2
    clock = FrameClock(WIRE)
    stamped = stamps(clock, reads[:lost] + reads[lost + 1:])  # it raised in a burst
    assert clock.renumbered == 1
    kept = sent[:lost] + sent[lost + 1:]
    after = [t - s for i, (s, (t, _)) in enumerate(zip(kept, stamped))
             if i > lost + 4 * LOSS_WINDOW]
    assert within_bounds(after), spread(after)
