"""Faults of the ROS 1 node's own, injected into each of its threads (docs/safety.md,
"A fault of the node's own"): one is said and dropped, and the node goes on; a lasting
one stops the chassis, says ``internal_fault`` and exits 1 for respawn."""
from __future__ import annotations

import os

import pytest

from helpers import ROOT, wait_until
from injection import (
    THREADS,
    Injection,
    exited_for_the_fault,
    lasting_fault_stops,
    one_fault_then_obeyed,
    said_and_alive,
)
from processes import up
from ros1_helpers import Diag, Latest
from wire import Repeater


class Commander:
    """Both sides at ``rpm`` on /CtrlCmd, ten times a second, as `rostopic pub -r 10`."""

    def __init__(self, rosclient) -> None:
        from dgvmsg.msg import DriverVelocity
        self.pub = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1,
                                       tcp_nodelay=True)
        self.rpm = 0

    def set(self, rpm: int) -> None:
        self.rpm = rpm

    def send(self) -> None:
        from dgvmsg.msg import DriverNode, DriverVelocity
        self.pub.publish(DriverVelocity(driver=[DriverNode(add=100, VRPM=self.rpm),
                                                DriverNode(add=101, VRPM=self.rpm)]))


def started(roscore, emu, start_node, rosclient, tmp_path, thread: str):
    inj = Injection(tmp_path, thread)
    node = start_node(emu.path, "115200", "1", "1", env=inj.env(roscore.env()))
    commander = Commander(rosclient)
    up(node, emu, commander.pub)
    return inj, node, commander


@pytest.mark.parametrize("thread", sorted(THREADS))
def test_one_fault_is_said_dropped_and_the_node_goes_on(roscore, emu, start_node, rosclient,
                                                       tmp_path, thread) -> None:
    from dgvmsg.msg import EncounterV
    inj, node, commander = started(roscore, emu, start_node, rosclient, tmp_path, thread)
    feedback = Latest(rosclient, "/DriverEncounterS", EncounterV)
    with Repeater(commander.send):
        one_fault_then_obeyed(emu, inj, commander.set)
        feedback.clear()
        assert wait_until(lambda: feedback.last is not None, 2.0)   # published again
    feedback.close()        # the module's client: a subscriber left behind is counted later
    said_and_alive(node, inj)


@pytest.mark.parametrize("thread", sorted(THREADS))
def test_a_lasting_fault_stops_the_chassis_says_so_and_exits_1(roscore, emu, start_node,
                                                              rosclient, tmp_path,
                                                              thread) -> None:
    from dgvmsg.msg import MotionState
    inj, node, commander = started(roscore, emu, start_node, rosclient, tmp_path, thread)
    motion = Latest(rosclient, "/motion_state", MotionState)
    diag = Diag(rosclient)
    with Repeater(commander.send):
        lasting_fault_stops(emu, inj, commander.set)
        assert wait_until(lambda: motion.last is not None and
                          motion.last.reasons[:1] == ["internal_fault"], 5.0), motion.last
        assert inj.logged.split(": ", 1)[1] in motion.last.detail
        if thread != "diagnostics":      # its own publishing is what broke there
            assert wait_until(lambda: diag.level("motion") == 2, 5.0)
            assert diag.status("motion").message.startswith("internal fault in ")
        assert wait_until(lambda: node.proc.poll() is not None, 10.0), node.log()
    motion.close()
    diag.sub.unregister()
    exited_for_the_fault(node, emu)


def test_a_dead_diagnostics_tick_does_not_blind_the_node(roscore, emu, start_node,
                                                        rosclient, tmp_path) -> None:
    """After a fault in the tick, a controller that falls silent is still reported."""
    from diagnostic_msgs.msg import DiagnosticArray

    from dgvmsg.msg import MotionState
    inj, node, commander = started(roscore, emu, start_node, rosclient, tmp_path,
                                   "diagnostics")
    motion = Latest(rosclient, "/motion_state", MotionState)
    diag = Latest(rosclient, "/diagnostics", DiagnosticArray)
    assert inj.once()
    diag.clear()
    assert wait_until(lambda: diag.last is not None, 5.0)   # a tick after the faulted one
    diag.close()
    emu.faults.silent = True
    assert wait_until(lambda: motion.last is not None and
                      list(motion.last.reasons) == ["no_feedback"], 5.0), motion.last
    motion.close()
    assert node.proc.poll() is None


@pytest.mark.parametrize("name", ["Controller-test.launch", "mctrl.launch", "sim.launch"])
def test_roslaunch_reads_a_respawn_with_its_delay(name: str) -> None:
    """roslaunch's own loader (what `roslaunch MCtrlNode NAME` runs) on the file."""
    import roslaunch.config
    config = roslaunch.config.load_config_default([os.path.join(ROOT, "launch", name)], None,
                                                  verbose=False)
    node = next(n for n in config.nodes if n.type == "MCtrlNode")
    assert node.respawn and not node.required and node.respawn_delay == 2.0
