"""The stall rule, frame by frame: what stalls, and what never looks like a stall."""
from __future__ import annotations

from typing import List, Optional, Sequence, Tuple

from mctrl_node.core.stall import BACKDATE_MAX, STALL_FRACTION, Stall, StallRule

FRAME = 0.05       # 20 Hz feedback


def run(rule: StallRule, seconds: float, commanded: Tuple[int, int],
        measured: Sequence[float], t0: float = 0.0) -> Tuple[Optional[Stall], float]:
    """Frames for ``seconds`` from ``t0``; the first stall and when it came."""
    t = t0
    while t < t0 + seconds:
        got = rule.update(t, commanded, measured)
        if got is not None:
            return got, t
        t += FRAME
    return None, t


def test_a_blocked_wheel_stalls_its_side_after_the_timeout() -> None:
    rule = StallRule(300, 1.0)
    got, t = run(rule, 3.0, (500, 500), [500.0, 500.0, 0.0, 500.0])   # LB still
    assert got is not None and got.side == "left" and got.wheels == ("LB",)
    assert 1.0 <= t <= 1.0 + FRAME + 1e-9
    assert got.commanded == 500 and got.measured == (500.0, 0.0)
    text = got.sentence()
    assert "left side" in text and "+500 RPM" in text and "LB +0" in text and "LF +500" in text


def test_turning_backwards_against_the_command_is_a_stall_and_forwards_slowly_too() -> None:
    got, _ = run(StallRule(300, 1.0), 2.0, (-400, 400), [50.0, 400.0, 50.0, 400.0])
    assert got is not None and got.side == "left" and got.wheels == ("LF", "LB")
    slow = 0.9 * STALL_FRACTION * 1000
    got, _ = run(StallRule(300, 1.0), 2.0, (1000, 1000), [1000.0, slow, 1000.0, 1000.0])
    assert got is not None and got.side == "right"


def test_what_is_not_a_stall() -> None:
    rule = StallRule(300, 1.0)
    assert run(rule, 5.0, (299, -299), [0.0] * 4)[0] is None           # below stall_rpm
    assert run(rule, 5.0, (500, -500), [400.0, -400.0, 400.0, -400.0])[0] is None  # following
    assert run(StallRule(300, 0.0), 5.0, (500, 500), [0.0] * 4)[0] is None       # off
    # a reversal shorter than the timeout: the wheels pass through zero, then follow
    rule, t, seen = StallRule(300, 1.0), 0.0, []
    for k in range(60):
        cmd = 800 if k < 20 else -800
        rpm = 800.0 if k < 20 else max(-800.0, 800.0 - 6000.0 * FRAME * (k - 19))
        seen.append(rule.update(t, (cmd, cmd), [rpm] * 4))
        t += FRAME
    assert seen == [None] * 60


def test_a_wheel_that_recovers_restarts_the_clock_and_reset_forgets() -> None:
    rule = StallRule(300, 1.0)
    assert run(rule, 0.9, (500, 500), [0.0, 500.0, 500.0, 500.0])[0] is None
    assert rule.update(0.95, (500, 500), [500.0] * 4) is None              # it turned
    got, t = run(rule, 3.0, (500, 500), [0.0, 500.0, 500.0, 500.0], t0=1.0)
    assert got is not None and t >= 1.95 - 1e-9          # from the last frame it turned
    rule.reset()
    assert run(rule, 0.9, (500, 500), [0.0] * 4, t0=10.0)[0] is None


def test_a_command_slowed_below_stall_rpm_forgets_the_wheels_watched() -> None:
    rule = StallRule(300, 1.0)
    assert run(rule, 0.9, (500, 500), [0.0] * 4)[0] is None         # watched, not yet
    assert not rule.watches((299, -299)) and rule.watches((0, -300))
    assert rule.update(0.95, (299, 299), [0.0] * 4) is None          # slowed: all follow
    got, t = run(rule, 3.0, (500, 500), [0.0] * 4, t0=1.0)
    assert got is not None and t >= 1.95 - 1e-9      # counted again from the slow frame


def test_after_a_stall_is_said_the_rule_starts_again() -> None:
    rule = StallRule(300, 0.5)
    stalls: List[Stall] = []
    for k in range(40):
        got = rule.update(k * FRAME, (500, 500), [0.0] * 4)
        if got is not None:
            stalls.append(got)
    assert len(stalls) == 3 and stalls[0].wheels == ("LF", "LB")


def test_after_a_silence_a_stop_is_not_dated_back_into_it() -> None:
    rule = StallRule(300, 1.0)
    assert rule.update(0.0, (500, 500), [500.0] * 4) is None
    got, t = run(rule, 3.0, (500, 500), [0.0] * 4, t0=2.0)    # 2 s without feedback
    assert got is not None and t >= 2.0 + 1.0 - BACKDATE_MAX - 1e-9
