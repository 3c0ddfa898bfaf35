"""bench/startup_phases.py: the ROS 1 node's start-up by phase, each phase found and in
the order the node goes through them (no timing asserted)."""
from __future__ import annotations

import os
import subprocess
import sys
from typing import Dict

import pytest

from helpers import LONG_ROS_FREE, ROOT

#: Phases in the order they happen, each causing the next: the one chain to the first
#: command obeyed, and the start-up's own end (a command can come before it).
CHAINS = (("the interpreter up", "rospy imported", "the node's modules imported",
           "init_node begins", "init_node done", "Publisher DriverEncounterS",
           "the driver made", "Subscriber CtrlCmd", "the first command received",
           "the first frame obeying it"),
          ("Subscriber CtrlCmd", "Service ~clear_fault", "the driver started"))


def phases(*args: str) -> Dict[str, float]:
    res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "startup_phases.py")]
                         + list(args), capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stdout + res.stderr
    lines = res.stdout.splitlines()
    assert lines[0].startswith("ms since the process started, median of"), res.stdout
    out = {}
    for line in lines[1:]:
        ms, what = line.split(None, 1)
        out[what.split(" (")[0]] = float(ms)
    return out


@LONG_ROS_FREE
@pytest.mark.parametrize("args", [("2",), ("1", "--no-byte-code")])
def test_every_phase_is_found_in_the_order_it_happens(args) -> None:
    got = phases(*args)
    for chain in CHAINS:
        assert all(what in got for what in chain), got
        times = [got[what] for what in chain]
        assert times == sorted(times), got
