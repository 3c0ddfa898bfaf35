"""cmd_vel driving the chassis: saturation, velocity and acceleration limits, non-finite
commands, the most recent source, ~set_motors_enabled and idle_mode free."""
from __future__ import annotations

import time

from helpers import wait_until
from mctrl_node.core import protocol as p
from processes import up
from ros1_helpers import (
    GEO,
    call,
    drive_for,
)
from ros_messages import twist
from wire import sides_since


# --- limits --------------------------------------------------------------------------------
def test_saturation_keeps_the_ratio_of_the_sides(roscore, emu, start_node, cmd_vel) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_max_linear_velocity:=0",
                      "_max_angular_velocity:=0", "_max_linear_acceleration:=0",
                      "_max_angular_acceleration:=0", "_max_rpm:=3000")
    up(node, emu, cmd_vel)
    v, w = 3.0, 2.0
    want_l, want_r = GEO.rpm_for(v, w)
    t0 = time.monotonic()
    cmd_vel.publish(twist(v, w))
    assert emu.wait_for(lambda: any(s != (0, 0) for s in sides_since(emu, t0)), 3.0)
    left, right = next(s for s in sides_since(emu, t0) if s != (0, 0))
    assert max(abs(left), abs(right)) == 3000
    assert abs(left / right - want_l / want_r) <= 0.01 * abs(want_l / want_r)


def test_velocity_limits_keep_the_arc(roscore, emu, start_node, cmd_vel) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_max_linear_velocity:=0.5",
                      "_max_angular_velocity:=1.0", "_max_linear_acceleration:=0",
                      "_max_angular_acceleration:=0")
    up(node, emu, cmd_vel)
    t0 = time.monotonic()
    cmd_vel.publish(twist(1.0, 1.0))             # linear is 2x over, angular 1x: scale 0.5
    assert emu.wait_for(lambda: any(s != (0, 0) for s in sides_since(emu, t0)), 3.0)
    left, right = next(s for s in sides_since(emu, t0) if s != (0, 0))
    want = GEO.rpm_for(0.5, 0.5)
    assert abs(left - want[0]) <= 1 and abs(right - want[1]) <= 1


def test_acceleration_limit_holds(roscore, emu, start_node, cmd_vel) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_max_linear_acceleration:=0.5")
    up(node, emu, cmd_vel)
    t0 = time.monotonic()
    drive_for(cmd_vel, 1.0, 0.0, 2.6)
    k = 60.0 / GEO.m_per_motor_rev                 # RPM per m/s
    target = round(1.0 * k)
    frames = [(r.time, r.command.left_rpm) for r in emu.received_since(t0)]
    assert frames[-1][1] == target                 # reached 1 m/s after ~2 s
    for t, rpm in frames:                          # never faster than 0.5 m/s^2 from t0
        assert rpm <= 0.5 * k * (t - t0) + 2, (t - t0, rpm)
    reached = next(t for t, rpm in frames if rpm == target)
    assert reached - t0 >= 2.0 - 0.05
    mid = [rpm for t, rpm in frames if 0.9 <= t - t0 <= 1.1]
    assert mid and all(0 < rpm < target for rpm in mid)   # a ramp, sent while it ramps


def test_non_finite_cmd_vel_is_rejected(roscore, emu, start_node, cmd_vel) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_max_linear_acceleration:=0")
    up(node, emu, cmd_vel)
    t0 = time.monotonic()
    cmd_vel.publish(twist(0.3, 0.0))
    assert emu.wait_for(lambda: any(s != (0, 0) for s in sides_since(emu, t0)), 3.0)
    t_cmd = time.monotonic()
    for bad in (float("nan"), float("inf"), -float("inf")):
        cmd_vel.publish(twist(bad, 0.0))
        time.sleep(0.1)   # pacing: a commander at 10 Hz
    assert wait_until(lambda: "rejected a non-finite command" in node.log(), 3.0)
    # they did not count as commands: the timeout of the good one still stops the robot
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)
    t_stop = next(r.time for r in emu.received_since(0.0) if r.time > t_cmd and r.command.is_stop)
    assert t_stop - t_cmd < 0.9


def test_the_most_recent_source_drives(roscore, emu, start_node, cmd_vel, rosclient) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1)
    node = start_node(emu.path, "115200", "1", "1", "_max_linear_acceleration:=0",
                      "_cmd_timeout:=0")
    up(node, emu, cmd_vel)
    assert wait_until(lambda: ctrl.get_num_connections() > 0, 10.0)
    t0 = time.monotonic()
    ctrl.publish(DriverVelocity(driver=[DriverNode(add=100, VRPM=111),
                                        DriverNode(add=101, VRPM=222)]))
    assert emu.wait_for(lambda: (111, 222) in sides_since(emu, t0), 3.0)
    t1 = time.monotonic()
    cmd_vel.publish(twist(0.2, 0.0))
    want = round(GEO.rpm_for(0.2, 0.0)[0])
    assert emu.wait_for(lambda: (want, want) in sides_since(emu, t1), 3.0)
    t2 = time.monotonic()
    ctrl.publish(DriverVelocity(driver=[DriverNode(add=100, VRPM=-50)]))
    assert emu.wait_for(lambda: (-50, 0) in sides_since(emu, t2), 3.0)   # right from 0
    ctrl.unregister()


def test_set_motors_enabled_and_idle_free(roscore, emu, start_node, cmd_vel) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_idle_mode:=free", "_cmd_timeout:=0",
                      "_max_linear_acceleration:=0")
    up(node, emu, cmd_vel)
    c = emu.last_command()
    assert (c.left_state, c.right_state) == (p.MOTOR_FREE, p.MOTOR_FREE)   # idle = coast
    t0 = time.monotonic()
    cmd_vel.publish(twist(0.2, 0.0))
    assert emu.wait_for(lambda: emu.last_command().left_rpm > 0, 3.0)
    assert "motors disabled" in call(roscore, "/MCtrlNode/set_motors_enabled", "false")
    t1 = time.monotonic()
    assert emu.wait_for(lambda: emu.last_command().left_rpm == 0, 2.0)
    cmd_vel.publish(twist(0.4, 0.0))             # ignored while disabled
    t_sent = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t_sent)) >= 4, 3.0)
    assert all(c.left_state == p.MOTOR_FREE and c.left_rpm == 0        # in wire order
               for c in emu.commands_from(t1, lambda c: c.left_state == p.MOTOR_FREE))
    call(roscore, "/MCtrlNode/set_motors_enabled", "true")
    t2 = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t2)) >= 4, 3.0)
    assert set(sides_since(emu, t2)) == {(0, 0)}   # no stale command resumes
    cmd_vel.publish(twist(0.2, 0.0))
    assert emu.wait_for(lambda: emu.last_command().left_rpm > 0, 3.0)
    assert any(c.left_rpm > 0 for c in emu.commands_since(t0))
