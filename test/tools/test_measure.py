"""``tools.measure``: count speeds from frames whose arrival times a busy machine bent."""
from __future__ import annotations

import random
from typing import List, Sequence

import pytest

from mctrl_node.tools import measure
from mctrl_node.tools.measure import Sample

HZ = 50.0
#: counts/s of each wheel: forward, backward, still, forward (a wrap on the way: 2^32)
SPEEDS = (400.0, -380.0, 0.0, 410.0)
START = (2 ** 32 - 100, 50, 7, 0)


def frames(seconds: float, held: Sequence[float] = (), hold: float = 0.0,
           jitter: float = 0.004, seed: int = 3) -> List[Sample]:
    """Frames made every 1/HZ s at SPEEDS, each read up to ``jitter`` late; those made
    within ``hold`` s after a time in ``held`` read together at its end."""
    rng = random.Random(seed)
    out = []
    for i in range(int(seconds * HZ)):
        made = i / HZ
        t = made + rng.uniform(0.0, jitter)
        for at in held:
            if at <= made < at + hold:
                t = at + hold + i * 1e-6
        a, b, c, d = (int(c + k * made) % 2 ** 32 for c, k in zip(START, SPEEDS))
        out.append(Sample(t, (a, b, c, d), 0x31))
    return sorted(out)


@pytest.mark.parametrize("held", [(), (0.02,), (0.5,), (0.8,), (0.1, 0.6)])
def test_speeds_are_not_bent_by_frames_held_up_on_their_way(held) -> None:
    """One second of frames, a fifth of it read late in one burst (or two): every speed
    stays within 0.5 % (one count in a second), where a plain least-squares fit is 1 to 10 %
    off."""
    speeds = measure.slopes(frames(1.0, held, 0.2))[0]
    for got, want in zip(speeds, SPEEDS):
        assert got == pytest.approx(want, rel=0.005, abs=0.5)


def test_a_steady_stream_keeps_every_frame() -> None:
    rows = measure.unwrapped(frames(1.0))
    assert len(measure.prompt(rows)) == len(rows)


def test_the_late_frames_are_the_ones_left_out() -> None:
    rows = measure.unwrapped(frames(1.0, (0.4,), 0.1))
    late = {t for t, _ in rows if 0.5 <= t < 0.5 + 1e-4}      # read at 0.5 + i us
    kept = {t for t, _ in measure.prompt(rows)}
    assert len(late) >= 4 and not late & kept
    assert len(kept) >= len(rows) - len(late) - 1


@pytest.mark.parametrize("held", [(), (0.0,), (1.0,), (1.85,)])
def test_the_feedback_rate_is_not_bent_by_frames_held_up(held) -> None:
    """Two seconds of frames at 20 Hz, 0.15 s of them read together: within 1 % (the
    frames over the time from the first to the last was up to 8 % off)."""
    rng = random.Random(5)
    samples = []
    for i in range(40):
        t = i / 20.0 + rng.uniform(0.0, 0.004)
        for at in held:
            if at <= i / 20.0 < at + 0.15:
                t = at + 0.15 + i * 1e-6
        samples.append(Sample(t, (0, 0, 0, 0), 0x31))
    assert measure.rate(sorted(samples)) == pytest.approx(20.0, rel=0.01)
