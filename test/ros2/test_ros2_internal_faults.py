"""Faults of the ROS 2 node's own, injected into each of its threads (docs/safety.md,
"A fault of the node's own"): one is said and dropped, and the node goes on; a lasting
one stops the chassis and says ``internal_fault``, then the plain node exits 1 for
respawn and the managed one goes through on_error to unconfigured."""
from __future__ import annotations

import itertools
import os
import time

import pytest

from helpers import wait_until
from injection import (
    THREADS,
    Injection,
    exited_for_the_fault,
    lasting_fault_stops,
    one_fault_then_obeyed,
    said_and_alive,
)
from processes import up
from ros2_helpers import Diag, Lifecycle, Recorder, command_publisher
from ros_messages import cmd
from wire import Repeater

#: Each managed node in a namespace of its own (a gone node's services linger a moment).
NAMESPACES = ("/fault{}".format(i) for i in itertools.count())


class Commander:
    """Both sides at ``rpm`` on CtrlCmd, ten times a second, as `ros2 topic pub -r 10`."""

    def __init__(self, rcl, topic: str = "/CtrlCmd") -> None:
        self.pub = command_publisher(rcl, topic)
        self.rpm = 0

    def set(self, rpm: int) -> None:
        self.rpm = rpm

    def send(self) -> None:
        cmd(self.pub, (100, self.rpm), (101, self.rpm))


def motion_log(rcl, topic: str = "/motion_state") -> Recorder:
    from dgvmsg.msg import MotionState
    from mctrl_node.ros2 import qos
    return Recorder(rcl, MotionState, topic, qos.LATCHED)


def internal_fault(log: Recorder) -> bool:
    got = log.snapshot()
    return bool(got) and list(got[-1].reasons[:1]) == ["internal_fault"]


def started(rcl, emu, start_node2, tmp_path, thread: str):
    inj = Injection(tmp_path, thread)
    node = start_node2(emu.path, "115200", "1", "1", env=inj.env(dict(os.environ)))
    commander = Commander(rcl)
    up(node, emu, commander.pub)
    return inj, node, commander


@pytest.mark.parametrize("thread", sorted(THREADS))
def test_one_fault_is_said_dropped_and_the_node_goes_on(rcl, emu, start_node2, tmp_path,
                                                       thread) -> None:
    from dgvmsg.msg import EncounterV
    inj, node, commander = started(rcl, emu, start_node2, tmp_path, thread)
    feedback = Recorder(rcl, EncounterV, "/DriverEncounterS")
    with Repeater(commander.send):
        one_fault_then_obeyed(emu, inj, commander.set)
        feedback.clear()
        assert wait_until(lambda: feedback.snapshot(), 2.0)     # published again
    feedback.close()        # the session's client: a reader left behind is counted later
    said_and_alive(node, inj)


@pytest.mark.parametrize("thread", sorted(THREADS))
def test_a_lasting_fault_stops_the_chassis_says_so_and_exits_1(rcl, emu, start_node2,
                                                              tmp_path, thread) -> None:
    inj, node, commander = started(rcl, emu, start_node2, tmp_path, thread)
    motion = motion_log(rcl)
    diag = Diag(rcl)
    with Repeater(commander.send):
        lasting_fault_stops(emu, inj, commander.set)
        assert wait_until(lambda: internal_fault(motion), 5.0), motion.snapshot()[-1:]
        if thread != "diagnostics":      # its own publishing is what broke there
            assert wait_until(lambda: diag.level("motion") == 2, 5.0)
        assert wait_until(lambda: node.proc.poll() is not None, 10.0), node.log()
    motion.close()
    diag.rec.close()
    exited_for_the_fault(node, emu)


@pytest.mark.parametrize("thread", ["reader", "writer"])
def test_a_managed_node_goes_through_on_error_and_can_be_configured_again(
        rcl, emu, start_node2, tmp_path, thread) -> None:
    inj = Injection(tmp_path, thread)
    ns = next(NAMESPACES)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p", "managed:=true",
                       "-r", "__ns:=" + ns, env=inj.env(dict(os.environ)))
    assert wait_until(lambda: "managed node: unconfigured" in node.log(), 20.0), node.log()
    life = Lifecycle(rcl, ns + "/MCtrlNode")
    motion = motion_log(rcl, ns + "/motion_state")
    commander = Commander(rcl, ns + "/CtrlCmd")
    try:
        assert life.set("configure") and life.set("activate")
        with Repeater(commander.send):
            lasting_fault_stops(emu, inj, commander.set)
            assert wait_until(lambda: internal_fault(motion), 5.0)
            assert wait_until(lambda: life.state() == "unconfigured", 10.0), node.log()
        assert "leaving active through on_error" in node.log()
        os.remove(inj.trigger)                     # the bug "fixed": a new driver runs
        t = time.monotonic()
        assert life.set("configure") and life.state() == "inactive"
        assert emu.wait_for(lambda: len(emu.received_since(t)) > 3, 5.0)
        assert node.proc.poll() is None
    finally:
        motion.close()
        life.close()


def test_a_dead_diagnostics_tick_does_not_blind_the_node(rcl, emu, start_node2,
                                                        tmp_path) -> None:
    inj, node, _ = started(rcl, emu, start_node2, tmp_path, "diagnostics")
    motion = motion_log(rcl)
    diag = Diag(rcl)
    assert inj.once()
    seen = len(diag.rec.snapshot())
    assert wait_until(lambda: len(diag.rec.snapshot()) > seen, 5.0)  # a tick after it
    diag.rec.close()
    emu.faults.silent = True
    assert wait_until(lambda: motion.snapshot() and
                      list(motion.snapshot()[-1].reasons) == ["no_feedback"], 5.0)
    motion.close()
    assert node.proc.poll() is None
