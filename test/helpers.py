"""Helpers shared by the tests: waiting on conditions, commanding the node, reading the
emulated wire. Fixtures are in ``conftest.py``."""
from __future__ import annotations

import os
import sys
import time
from typing import Callable, List, Tuple

#: The repository (through the links of a workspace's package folder, as run_tests sees it).
ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.sim import emulator  # noqa: E402


def wait_until(predicate: Callable[[], bool], timeout: float = 5.0, step: float = 0.01) -> bool:
    """Poll ``predicate`` until it holds or ``timeout`` passes."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


def cmd(pub, *pairs) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub.publish(DriverVelocity(driver=[DriverNode(add=a, VRPM=v) for a, v in pairs]))


def frames_since(emu: emulator.Emulator, t: float) -> List[str]:
    return [p.hexdump(c.encode()) for c in emu.commands_since(t)]


def sides_since(emu: emulator.Emulator, t: float) -> List[Tuple[int, int]]:
    return [(c.left_rpm, c.right_rpm) for c in emu.commands_since(t)]


def up(node, emu: emulator.Emulator, pub=None, timeout: float = 20.0) -> None:
    """Wait until the node writes to the port and has subscribed (and, given a publisher,
    until it is connected to the node)."""
    assert emu.wait_for(lambda: len(emu.received) > 0, timeout), node.log()
    assert wait_until(lambda: "keepalive" in node.log(), timeout), node.log()
    if pub is not None:
        assert wait_until(lambda: pub.get_num_connections() > 0, timeout), node.log()
        time.sleep(0.2)  # the connection's header exchange finishes after the count rises


