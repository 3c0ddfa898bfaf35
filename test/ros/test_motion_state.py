"""``motion_state``, the stall rule and ``~clear_fault`` on ROS 1, against the emulator:
a blocked wheel while driving, each other reason set and cleared by its cause, a late
subscriber (docs/safety.md, "Why it will not move")."""
from __future__ import annotations

import dataclasses
import os
import random
import time
from typing import Callable, List, Optional

from helpers import send_until, wait_until
from mctrl_node.core import motion
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator
from processes import up
from ros1_helpers import Diag, Latest, call
from wire import emulated_causes

STALL_TIMEOUT = 1.0
KEEPALIVE = 0.1
#: Beyond the rule's own timeout: the odometry's velocity window (0.1 s), a feedback
#: frame's gap (50 ms) and a loaded machine's scheduling.
SLACK = 0.5


def motion_log(rosclient) -> Latest:
    from dgvmsg.msg import MotionState
    return Latest(rosclient, "/motion_state", MotionState)


def reasons_are(log: Latest, *want: str) -> Callable[[], bool]:
    return lambda: log.last is not None and tuple(log.last.reasons) == want


def ctrlcmd(rosclient):
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1, tcp_nodelay=True)
    return pub, lambda rpm: pub.publish(DriverVelocity(driver=[
        DriverNode(add=100, VRPM=rpm), DriverNode(add=101, VRPM=rpm)]))


def block(emu: emulator.Emulator, *wheels: str) -> float:
    """The wheels stop turning (commanded, their encoders still): from when."""
    emu.firmware.truth = dataclasses.replace(emu.firmware.truth, blocked_wheels=wheels)
    return time.monotonic()


def commanding(send: Callable[[int], None], rpm: int, seconds: float) -> None:
    """A commander at 20 Hz for ``seconds``."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        send(rpm)
        time.sleep(0.05)                                   # pacing: a 20 Hz commander


def first_stop_after(emu: emulator.Emulator, t: float) -> Optional[float]:
    stops = [c.time for c in emu.received_since(t) if c.command.is_stop]
    return stops[0] if stops else None


def test_a_blocked_wheel_stops_both_sides_until_zero_or_clear_fault(
        roscore, emu, start_node, rosclient) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    log = motion_log(rosclient)
    pub, send = ctrlcmd(rosclient)
    diag = Diag(rosclient)
    up(node, emu, pub)
    assert wait_until(lambda: log.last is not None and log.last.can_move, 10.0)
    assert list(log.last.reasons) == [] and log.last.detail.startswith("can move")
    assert send_until(lambda: send(600), lambda: emu.last_command().left_rpm == 600)
    t_block = block(emu, "LB")
    assert send_until(lambda: send(600), reasons_are(log, motion.STALLED), 5.0), node.log()
    stop = first_stop_after(emu, t_block)
    assert stop is not None and stop - t_block <= STALL_TIMEOUT + KEEPALIVE + SLACK
    assert "left side" in log.last.detail and "LB" in log.last.detail
    assert not log.last.can_move
    assert wait_until(lambda: diag.level("motion") == 2, 5.0)
    commanding(send, 600, 1.0)                                     # ignored: still stopped
    assert all(c.is_stop for c in emu.commands_from(t_block, lambda c: c.is_stop))
    assert node.log().count("stalled: the left side") == 1       # said once
    assert "CtrlCmd ignored: the chassis is stalled" in node.log()
    assert "Traceback" not in node.log() and "bad callback" not in node.log()
    block(emu)                                                     # freed
    assert send_until(lambda: send(0), lambda: log.last.can_move, 5.0)    # zero clears it
    assert send_until(lambda: send(600), lambda: emu.last_command().left_rpm == 600)
    block(emu, "RF")
    assert send_until(lambda: send(600), reasons_are(log, motion.STALLED), 5.0)
    assert "right side" in log.last.detail
    block(emu)
    answer = call(roscore, "/MCtrlNode/clear_fault")
    assert "success: True" in answer and "cleared the stall" in answer, answer
    assert send_until(lambda: send(600), lambda: emu.last_command().left_rpm == 600)
    assert "no fault to clear" in call(roscore, "/MCtrlNode/clear_fault")
    log.close()
    diag.sub.unregister()
    pub.unregister()


def test_the_command_timeout_ends_a_stall(roscore, emu, start_node, rosclient) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0.5",
                      "_stall_timeout:=0.5")
    log = motion_log(rosclient)
    pub, send = ctrlcmd(rosclient)
    up(node, emu, pub)
    block(emu, "LF", "LB")
    assert send_until(lambda: send(-800), reasons_are(log, motion.STALLED), 5.0), node.log()
    assert wait_until(lambda: log.last.can_move, 3.0)          # nobody commands: cleared
    assert "stall cleared" in node.log()
    log.close()
    pub.unregister()


def test_a_slow_or_reversing_chassis_does_not_stall(roscore, emu, start_node,
                                                    rosclient) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    log = motion_log(rosclient)
    pub, send = ctrlcmd(rosclient)
    up(node, emu, pub)
    emu.firmware.truth = dataclasses.replace(emu.firmware.truth, deadband=250.0)
    assert send_until(lambda: send(200), lambda: emu.last_command().left_rpm == 200)
    for rpm in (200, 3500, -3500, 3500, -3500):           # below stall_rpm, then reversals
        commanding(send, rpm, 1.5)
    assert log.last.can_move and "stalled" not in node.log()
    log.close()
    pub.unregister()


def test_each_reason_is_set_and_cleared_by_its_cause(roscore, emu, start_node,
                                                     rosclient) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    log = motion_log(rosclient)
    up(node, emu)
    assert wait_until(lambda: log.last is not None and log.last.can_move, 10.0)
    causes: List = [(motion.MOTORS_DISABLED,
                      lambda: call(roscore, "/MCtrlNode/set_motors_enabled", "false"),
                      lambda: call(roscore, "/MCtrlNode/set_motors_enabled", "true"))]
    for key, cause, cure in causes + emulated_causes(emu):
        cause()
        assert wait_until(reasons_are(log, key), 10.0), (key, log.last, node.log())
        if key == motion.DRIVER_FAULT:
            assert "RF" in log.last.detail
        late = motion_log(rosclient)                  # latched: the state now, at once
        assert wait_until(reasons_are(late, key), 5.0), key
        late.close()
        cure()
        assert wait_until(lambda: log.last.can_move, 10.0), (key, log.last, node.log())
    log.close()


def test_a_disabled_bumper_is_no_reason(roscore, emu, start_node, rosclient) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_front_bumper:=false")
    log = motion_log(rosclient)
    up(node, emu)
    emu.firmware.set_reported(obstacle=p.OBST_FRONT | p.OBST_REAR)
    assert wait_until(reasons_are(log, motion.BUMPER_REAR), 10.0), log.last
    log.close()


def test_the_stop_frame_is_braked_and_no_frame_after_it_drives(roscore, emu, start_node,
                                                              rosclient) -> None:
    """While stalled, every frame is the braked stop, whatever the commands say."""
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0", "_idle_mode:=free")
    log = motion_log(rosclient)
    pub, send = ctrlcmd(rosclient)
    up(node, emu, pub)
    t_block = block(emu, "RB")
    assert send_until(lambda: send(900), reasons_are(log, motion.STALLED), 5.0), node.log()
    t = time.monotonic()
    assert send_until(lambda: send(900), lambda: len(emu.commands_since(t)) >= 5, 3.0)
    braked = emu.commands_from(t_block, lambda c: c.left_state == p.MOTOR_STOP)  # wire order
    assert len(braked) >= 5 and {(c.left_rpm, c.right_rpm) for c in braked} == {(0, 0)}
    assert all(c.left_state == c.right_state == p.MOTOR_STOP for c in braked)
    log.close()
    pub.unregister()


SOAK = os.environ.get("MCTRL_SOAK") == "1"
#: ``make soak``: five minutes of random driving; ``make test``: its first 10 s.
RANDOM_DRIVE_SECONDS = 300.0 if SOAK else 10.0


def test_random_driving_with_reversals_wraps_and_timeouts_never_stalls(
        roscore, rosclient, start_node, tmp_path) -> None:
    """Random CtrlCmd and cmd_vel commands, full-speed reversals, pauses longer than the
    command timeout, the encoders wrapping past 2^32 and back: no stall, ever."""
    from geometry_msgs.msg import Twist
    rng = random.Random(20261218)
    start = 2 ** 32 - 300                         # 0.3 m before the wrap
    with emulator.Emulator(link_path=str(tmp_path / "tty"), encoders=(start,) * 4) as emu:
        node = start_node(emu.path, "115200", "1", "1")
        log = motion_log(rosclient)
        pub, send = ctrlcmd(rosclient)
        vel = rosclient.Publisher("/cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
        up(node, emu, pub)
        seen = set()
        wrapped = set()
        for rpm, hold in ((1200, 1.5), (-1200, 3.0)):   # past the wrap and back, for sure
            commanding(send, rpm, hold)
            wrapped.add(emu.firmware.counts[0] >= 2 ** 32)
        end = time.monotonic() + RANDOM_DRIVE_SECONDS
        while time.monotonic() < end:
            kind, hold = rng.random(), rng.uniform(0.2, 2.0)
            if kind < 0.15:
                time.sleep(hold)                  # silence: the command timeout stops it
            elif kind < 0.6:
                commanding(send, rng.choice([-3500, -1200, -400, 0, 400, 1200, 3500]), hold)
            else:
                twist = Twist()
                twist.linear.x, twist.angular.z = rng.uniform(-1.0, 1.0), rng.uniform(-2, 2)
                commanding(lambda _rpm: vel.publish(twist), 0, hold)
            if log.last is not None:
                seen.update(log.last.reasons)
        assert motion.STALLED not in seen and "stalled" not in node.log(), node.log()
        assert wrapped == {True, False}               # the counts did wrap, both ways
        log.close()
        pub.unregister()
        vel.unregister()
