"""``motion_state`` (transient local), the stall rule and ``~/clear_fault`` on ROS 2,
against the emulator: a blocked wheel while driving, each other reason set and cleared
by its cause, the managed node's states, a late subscriber (docs/safety.md, "Why it will
not move")."""
from __future__ import annotations

import dataclasses
import time
from typing import Callable, List

from helpers import send_until, wait_until
from mctrl_node.core import motion
from mctrl_node.sim import emulator
from processes import up
from ros2_helpers import Lifecycle, Recorder, call, command_publisher, drive_until
from ros_messages import cmd
from wire import emulated_causes

STALL_TIMEOUT = 1.0
KEEPALIVE = 0.1
#: Beyond the rule's own timeout: the odometry's velocity window (0.1 s), a feedback
#: frame's gap (50 ms) and a loaded machine's scheduling.
SLACK = 0.5


def motion_log(rcl, topic: str = "/motion_state") -> Recorder:
    from dgvmsg.msg import MotionState
    from mctrl_node.ros2 import qos
    return Recorder(rcl, MotionState, topic, qos.LATCHED)


def last(log: Recorder):
    got = log.snapshot()
    return got[-1] if got else None


def reasons_are(log: Recorder, *want: str) -> Callable[[], bool]:
    return lambda: last(log) is not None and tuple(last(log).reasons) == want


def can_move(log: Recorder) -> Callable[[], bool]:
    return lambda: last(log) is not None and last(log).can_move


def block(emu: emulator.Emulator, *wheels: str) -> float:
    emu.firmware.truth = dataclasses.replace(emu.firmware.truth, blocked_wheels=wheels)
    return time.monotonic()


def clear_fault(rcl, ns: str = ""):
    from std_srvs.srv import Trigger
    return call(rcl, Trigger, ns + "/MCtrlNode/clear_fault", Trigger.Request())


def test_a_blocked_wheel_stops_both_sides_until_zero_or_clear_fault(rcl, emu,
                                                                    start_node2) -> None:
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p", "cmd_timeout:=0.0")
    log = motion_log(rcl)
    pub = command_publisher(rcl)
    up(node, emu, pub)
    assert wait_until(can_move(log), 10.0) and list(last(log).reasons) == []
    drive_until(emu, pub, 600)
    t_block = block(emu, "LB")
    assert send_until(lambda: cmd(pub, (100, 600), (101, 600)),
                      reasons_are(log, motion.STALLED), 5.0), node.log()
    stops = [r.time for r in emu.received_since(t_block) if r.command.is_stop]
    assert stops and stops[0] - t_block <= STALL_TIMEOUT + KEEPALIVE + SLACK
    assert "left side" in last(log).detail and "~/clear_fault" in last(log).detail
    t = time.monotonic()
    send_until(lambda: cmd(pub, (100, 600), (101, 600)), lambda: time.monotonic() > t + 1.0)
    assert all(c.is_stop for c in emu.commands_from(t_block, lambda c: c.is_stop))  # ignored
    assert "CtrlCmd ignored: the chassis is stalled" in node.log()
    late = motion_log(rcl)                                      # transient local
    assert wait_until(reasons_are(late, motion.STALLED), 5.0), (late.snapshot(), last(log))
    late.close()
    block(emu)
    answer = clear_fault(rcl)
    assert answer.success and "cleared the stall" in answer.message, answer.message
    drive_until(emu, pub, 600)
    block(emu, "RF")
    assert send_until(lambda: cmd(pub, (100, 600), (101, 600)),
                      reasons_are(log, motion.STALLED), 5.0)
    block(emu)
    assert send_until(lambda: cmd(pub, (100, 0), (101, 0)), can_move(log), 5.0)  # zero
    drive_until(emu, pub, 600)
    assert node.log().count("stalled: the right side") == 1
    assert "Traceback" not in node.log()
    log.close()


def test_each_reason_is_set_and_cleared_by_its_cause(rcl, emu, start_node2) -> None:
    from std_srvs.srv import SetBool
    node = start_node2(emu.path, "115200", "1", "1")
    log = motion_log(rcl)
    up(node, emu)
    assert wait_until(can_move(log), 10.0)
    def switch(on: bool) -> Callable[[], object]:
        return lambda: call(rcl, SetBool, "/MCtrlNode/set_motors_enabled",
                            SetBool.Request(data=on))
    causes: List = [(motion.MOTORS_DISABLED, switch(False), switch(True))]
    for key, cause, cure in causes + emulated_causes(emu):
        cause()
        assert wait_until(reasons_are(log, key), 10.0), (key, last(log), node.log())
        cure()
        assert wait_until(can_move(log), 10.0), (key, last(log), node.log())
    assert "no fault to clear; the chassis can move" in clear_fault(rcl).message
    log.close()


def test_the_managed_nodes_states_are_reasons(rcl, emu, start_node2) -> None:
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p", "managed:=true",
                       "-r", "__ns:=/motion")
    assert wait_until(lambda: "managed node: unconfigured" in node.log(), 20.0), node.log()
    life = Lifecycle(rcl, "/motion/MCtrlNode")
    log = motion_log(rcl, "/motion/motion_state")
    assert life.set("configure")
    assert wait_until(reasons_are(log, motion.INACTIVE), 10.0), node.log()
    assert "ros2 lifecycle set /motion/MCtrlNode activate" in last(log).detail
    assert life.set("activate") and wait_until(can_move(log), 5.0)
    assert life.set("deactivate") and wait_until(reasons_are(log, motion.INACTIVE), 5.0)
    answer = clear_fault(rcl, "/motion")
    assert not answer.success and "still holding the chassis" in answer.message
    assert life.set("cleanup") and life.set("configure")       # made again, published again
    late = motion_log(rcl, "/motion/motion_state")
    assert wait_until(reasons_are(late, motion.INACTIVE), 10.0)
    late.close()
    log.close()
    life.close()
