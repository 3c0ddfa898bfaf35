"""Faults of the program's own (core/faults.py): the lasting rule, said once then
throttled, and the guard that catches them."""
from __future__ import annotations

from typing import List, Tuple

import pytest

from mctrl_node.core import faults


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def watch() -> Tuple[faults.FaultWatch, List[str], List[Tuple[str, str]], Clock]:
    said: List[str] = []
    lasting: List[Tuple[str, str]] = []
    clock = Clock()
    w = faults.FaultWatch(said.append, lambda where, line: lasting.append((where, line)),
                          clock=clock)
    return w, said, lasting, clock


def test_three_faults_in_one_place_within_the_window_are_lasting_once() -> None:
    w, said, lasting, clock = watch()
    for _ in range(faults.LASTING_COUNT - 1):
        w.caught("reader", IndexError("tuple index out of range"))
        clock.t += 1.0
    assert not lasting and not w.lasting
    w.caught("reader", IndexError("tuple index out of range"))
    assert lasting == [("reader", "IndexError: tuple index out of range")]
    assert w.lasting == "reader: IndexError: tuple index out of range"
    w.caught("reader", IndexError("again"))
    assert len(lasting) == 1 and w.count == faults.LASTING_COUNT + 1


def test_faults_spread_out_or_in_different_places_are_not_lasting() -> None:
    w, _, lasting, clock = watch()
    for _ in range(10):
        w.caught("writer", ValueError("x"))
        clock.t += faults.LASTING_WINDOW / (faults.LASTING_COUNT - 1) + 0.01
    for where in ("reader", "writer", "diagnostics"):
        w.caught(where, ValueError("x"))
    assert not lasting and w.count == 13 and w.last == "diagnostics: ValueError: x"


def test_the_traceback_is_said_once_and_a_recurring_fault_at_most_every_period() -> None:
    w, said, _, clock = watch()

    def fail() -> None:
        raise KeyError("wheel")
    for _ in range(5):
        try:
            fail()
        except KeyError as err:
            w.caught("CtrlCmd", err)
        clock.t += faults.LASTING_WINDOW + 1.0     # never lasting
    # 6 s apart: the first, then the third (12 s on) and the fifth (24 s on)
    assert len(said) == 3, said
    assert said[0].startswith("internal fault in CtrlCmd (dropped; the node goes on): "
                              "KeyError: 'wheel'\nTraceback (most recent call last):")
    assert "in fail" in said[0]
    assert said[1] == "internal fault in CtrlCmd again (3 faults in all): KeyError: 'wheel'"
    assert said[2].startswith("internal fault in CtrlCmd again (5 faults in all)")


def test_the_guard_catches_a_fault_and_lets_an_exit_through() -> None:
    w, said, _, _ = watch()
    ran: List[str] = []
    with w.guard("clear_fault"):
        raise RuntimeError("bug")
    ran.append("after")                            # the block's fault did not escape
    assert ran == ["after"] and w.last == "clear_fault: RuntimeError: bug"
    with pytest.raises(KeyboardInterrupt):
        with w.guard("clear_fault"):
            raise KeyboardInterrupt
    with w.guard("clear_fault"):
        pass
    assert w.count == 1
