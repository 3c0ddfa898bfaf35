"""Parameters the ROS 2 way (descriptors, --params-file, live changes refused with a
reason) and the node's services."""
from __future__ import annotations

import os
import time

from helpers import ROOT, send_until, wait_until
from processes import up
from ros2_helpers import Recorder, call, command_publisher, drive_until
from ros_messages import cmd
from wire import sides_since

PARAMS_FILE = os.path.join(ROOT, "config", "mctrl.ros2.yaml")


def set_param(rcl, name: str, value):
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    req = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
    return call(rcl, SetParameters, "/MCtrlNode/set_parameters", req).results[0]


def describe(rcl, *names: str):
    from rcl_interfaces.srv import DescribeParameters
    return call(rcl, DescribeParameters, "/MCtrlNode/describe_parameters",
                DescribeParameters.Request(names=list(names))).descriptors


def test_every_parameter_is_declared_with_a_descriptor(rcl, emu, start_node2) -> None:
    from rcl_interfaces.srv import ListParameters

    from mctrl_node.core import settings
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "--params-file", PARAMS_FILE)
    up(node, emu)
    listed = call(rcl, ListParameters, "/MCtrlNode/list_parameters",
                  ListParameters.Request()).result.names
    assert set(settings.PARAM_NAMES) <= set(listed)
    d = {x.name: x for x in describe(rcl, "rate", "max_rpm", "cmd_timeout", "port",
                                     "battery_warn_percentage")}
    assert d["rate"].read_only and "[Hz]" in d["rate"].description
    assert not d["max_rpm"].read_only and d["max_rpm"].integer_range[0].to_value == 3500
    assert not d["cmd_timeout"].read_only and "[s]" in d["cmd_timeout"].description
    assert d["battery_warn_percentage"].floating_point_range[0].to_value == 100.0
    assert d["port"].read_only


def test_live_parameters_change_and_bad_values_are_refused(rcl, emu, start_node2) -> None:
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "--params-file", PARAMS_FILE)
    up(node, emu, pub)
    assert set_param(rcl, "max_rpm", 500).successful
    t0 = time.monotonic()
    assert send_until(lambda: cmd(pub, (100, 3000), (101, 3000)),
                      lambda: (500, 500) in sides_since(emu, t0))
    assert (3000, 3000) not in sides_since(emu, t0)
    bad = set_param(rcl, "cmd_timeout", -1.0)
    assert not bad.successful and "cmd_timeout" in bad.reason and "range" in bad.reason
    wrong = set_param(rcl, "cmd_timeout", 1)        # an integer for a double
    assert not wrong.successful
    fixed = set_param(rcl, "port", "/dev/ttyUSB9")
    assert not fixed.successful and "read-only" in fixed.reason
    assert set_param(rcl, "cmd_timeout", 0.2).successful
    t1 = drive_until(emu, pub, 200)
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)
    t_stop = next(r.time for r in emu.received_since(0.0) if r.time > t1 and r.command.is_stop)
    assert t_stop - t1 < 0.45        # the new 0.2 s timeout, not the old 0.5 s


def test_params_file_and_positional_arguments(rcl, emu, start_node2, tmp_path) -> None:
    f = tmp_path / "p.yaml"
    f.write_text("/**:\n  ros__parameters:\n    port: /dev/nonexistent\n    max_rpm: 300\n"
                 "    left_dir: -1\n")
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "--params-file", str(f))
    up(node, emu, pub)                        # the positional port wins over the file's
    t0 = time.monotonic()
    assert send_until(lambda: cmd(pub, (100, 1000), (101, 1000)),   # the file's max_rpm;
                      lambda: (300, 300) in sides_since(emu, t0))   # positional LEFT_DIR 1


def test_unknown_parameter_is_warned(emu, start_node2) -> None:
    node = start_node2(emu.path, "--ros-args", "-p", "cmd_timout:=1.0")
    up(node, emu)
    assert wait_until(lambda: "unknown parameter cmd_timout" in node.log(), 5.0), node.log()


def test_set_motors_enabled_and_reset_odometry(rcl, emu, start_node2) -> None:
    from nav_msgs.msg import Odometry
    from std_srvs.srv import Empty, SetBool

    from mctrl_node.core import protocol as p
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu, pub)
    odom = Recorder(rcl, Odometry, "/odom")
    try:
        drive_until(emu, pub, 600)
        assert wait_until(lambda: odom.snapshot() and
                          odom.snapshot()[-1].pose.pose.position.x > 0.2, 10.0)
        off = call(rcl, SetBool, "/MCtrlNode/set_motors_enabled", SetBool.Request(data=False))
        assert off.success and "disabled" in off.message
        t0 = time.monotonic()
        cmd(pub, (100, 500), (101, 500))
        assert emu.wait_for(lambda: any(c.left_state == p.MOTOR_FREE
                                        for c in emu.commands_since(t0)), 2.0)
        assert all(c.left_rpm == 0 for c in emu.commands_since(t0))
        on = call(rcl, SetBool, "/MCtrlNode/set_motors_enabled", SetBool.Request(data=True))
        assert on.success
        assert emu.wait_for(lambda: emu.firmware.rpm == [0.0, 0.0], 3.0)
        call(rcl, Empty, "/MCtrlNode/reset_odometry", Empty.Request())
        n = len(odom.snapshot())
        odom.wait(n + 3)
        assert abs(odom.snapshot()[-1].pose.pose.position.x) < 0.02   # a few counts late
        assert "reset_odometry" in node.log()
    finally:
        odom.close()
