"""The ROS 2 node as integrators run it: launch_ros's command lines for several robots,
no port opened but the node's own, sim time, QoS overrides and stamped commands."""
from __future__ import annotations

import ctypes
import os
import subprocess
import time

import pytest
import yaml

from helpers import ROOT, holds_for, send_until, wait_until
from mctrl_node.sim import emulator
from processes import up
from ros2_helpers import Recorder, call, command_publisher, drive_until, send_twist, twist_publisher

CONFIG = os.path.join(ROOT, "config", "mctrl.ros2.yaml")
IN_OPEN = 0x20
#: What launch_ros puts first for Node(name='MCtrlNode', namespace='robot3').
NAMED = ["-r", "__node:=MCtrlNode"]


class OpenWatch:
    """inotify on one path: did any process open it?"""

    def __init__(self, path: str) -> None:
        self._libc = ctypes.CDLL(None, use_errno=True)
        self.fd = self._libc.inotify_init1(os.O_NONBLOCK)
        assert self.fd >= 0 and self._libc.inotify_add_watch(
            self.fd, path.encode(), IN_OPEN) >= 0, os.strerror(ctypes.get_errno())

    def opened(self) -> bool:
        try:
            return len(os.read(self.fd, 4096)) > 0
        except BlockingIOError:
            return False

    def close(self) -> None:
        os.close(self.fd)


def config_with_port(tmp_path, port: str) -> str:
    """config/mctrl.ros2.yaml with another default port (a pty stands for /dev/ttyUSB0)."""
    data = yaml.safe_load(open(CONFIG, encoding="utf-8"))
    data["/**"]["ros__parameters"]["port"] = port
    f = tmp_path / "mctrl.ros2.yaml"
    f.write_text(yaml.dump(data))
    return str(f)


def launch_dict(tmp_path, fqn: str, params: dict) -> str:
    """launch_ros's temporary file for a dict in ``parameters=[...]``."""
    f = tmp_path / "launch_params_{}".format(fqn.strip("/").replace("/", "_"))
    f.write_text(yaml.dump({fqn: {"ros__parameters": params}}, default_flow_style=False))
    return str(f)


@pytest.fixture
def second_emu(tmp_path):
    e = emulator.Emulator(link_path=str(tmp_path / "ttyROBOT3")).start()
    yield e
    e.stop()


def test_two_robots_from_xml_and_python_launch_files(rcl, emu, second_emu, tmp_path,
                                                     start_node2) -> None:
    """robot1: mctrl.launch.xml's <param from> on the file's default port; robot3: a
    Python launch file's Node(namespace='robot3', parameters=[file, {'port': ...}])."""
    config = config_with_port(tmp_path, emu.path)
    mine = launch_dict(tmp_path, "/robot3/MCtrlNode", {"port": second_emu.path})
    pub1, pub3 = command_publisher(rcl), command_publisher(rcl, "/robot3/CtrlCmd")
    first = start_node2("--ros-args", *NAMED, "--params-file", config)
    up(first, emu, pub1)
    third = start_node2("--ros-args", *NAMED, "-r", "__ns:=/robot3", "--params-file", config,
                        "--params-file", mine)
    up(third, second_emu, pub3)
    t0 = drive_until(second_emu, pub3, 300)
    assert all(c.left_rpm == 0 for c in emu.commands_since(t0))     # robot1 stands
    drive_until(emu, pub1, 200)
    assert first.proc.poll() is None and third.proc.poll() is None


def test_no_port_but_the_nodes_own_is_ever_opened(rcl, second_emu, tmp_path,
                                                  start_node2) -> None:
    decoy = tmp_path / "ttyUSB0"               # the file-wide port, another robot's
    decoy.write_text("")
    config = config_with_port(tmp_path, str(decoy))
    mine = launch_dict(tmp_path, "/robot3/MCtrlNode", {"port": second_emu.path})
    watch = OpenWatch(str(decoy))
    try:
        pub3 = command_publisher(rcl, "/robot3/CtrlCmd")
        node = start_node2("--ros-args", *NAMED, "-r", "__ns:=/robot3", "--params-file",
                           config, "--params-file", mine)
        up(node, second_emu, pub3)
        drive_until(second_emu, pub3, 300)
        assert not watch.opened(), "the node opened {}".format(decoy)
        open(str(decoy)).close()
        assert watch.opened()                  # the watch itself sees an open
    finally:
        watch.close()


def test_use_sim_time_stamps_follow_clock_and_the_safety_clocks_do_not(rcl, emu,
                                                                       start_node2) -> None:
    from builtin_interfaces.msg import Time
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    clock = rcl.node.create_publisher(Clock, "/clock", 10)
    odom = Recorder(rcl, Odometry, "/odom")
    pub = command_publisher(rcl)
    try:
        node = start_node2(emu.path, "--ros-args", "-p", "use_sim_time:=true")
        up(node, emu, pub)

        def sim_stamped() -> bool:
            clock.publish(Clock(clock=Time(sec=1000)))
            msgs = odom.snapshot()
            return bool(msgs) and msgs[-1].header.stamp.sec == 1000
        assert wait_until(sim_stamped, 15.0), node.log()
        # /clock stands still at 1000 s: the command timeout still stops the wheels
        drive_until(emu, pub, 300)
        last_sent = time.monotonic()
        assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)
        stop = next(r.time for r in emu.received_since(last_sent)
                    if r.time > last_sent and r.command.is_stop)
        assert stop - last_sent < 1.0           # cmd_timeout 0.5 s of monotonic time
        assert "unknown parameter" not in node.log(), node.log()
    finally:
        odom.close()
        rcl.node.destroy_publisher(clock)


def test_qos_overrides_apply_to_the_state_publishers(rcl, emu, start_node2) -> None:
    from rclpy.qos import ReliabilityPolicy
    node = start_node2(emu.path, "--ros-args",
                       "-p", "qos_overrides./odom.publisher.reliability:=best_effort",
                       "-p", "qos_overrides./odom.publisher.depth:=5",
                       "-p", "qos_overrides./CtrlCmd.subscription.depth:=10")
    up(node, emu)
    assert wait_until(lambda: rcl.node.get_publishers_info_by_topic("/odom"), 10.0)
    info = rcl.node.get_publishers_info_by_topic("/odom")[0]
    assert info.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
    joints = rcl.node.get_publishers_info_by_topic("/joint_states")[0]
    assert joints.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    from rcl_interfaces.srv import GetParameters
    got = call(rcl, GetParameters, "/MCtrlNode/get_parameters",
               GetParameters.Request(names=["qos_overrides./odom.publisher.depth"]))
    assert got.values[0].integer_value == 5
    assert wait_until(lambda: "/CtrlCmd.subscription.depth is not applied" in node.log(), 5.0)
    assert "unknown parameter qos_overrides./odom" not in node.log()


def test_a_qos_override_that_would_block_the_reader_is_refused(emu) -> None:
    out = subprocess.run(["MCtrlNode", emu.path, "--ros-args",
                          "-p", "qos_overrides./odom.publisher.history:=keep_all"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2, out.stderr
    assert "keep_all is refused" in out.stderr and "Traceback" not in out.stderr
    assert emu.wait_for(lambda: emu.received and emu.last_command().is_stop, 2.0)


def drives(emu, node, pub, **stamp) -> bool:
    t0 = time.monotonic()
    return send_until(lambda: send_twist(node, pub, 0.3, **stamp),
                      lambda: any(c.left_rpm > 0 for c in emu.commands_since(t0)), 3.0)


def test_stamped_commands_drive_and_stale_ones_do_not(emu, participant, start_node2) -> None:
    vel = twist_publisher(participant, stamped=True)
    node = start_node2(emu.path, "--ros-args", "-p", "enable_stamped_cmd_vel:=true")
    up(node, emu, vel)
    assert drives(emu, participant, vel)
    assert drives(emu, participant, vel, zero=True)   # a zero stamp counts as now
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)
    assert not drives(emu, participant, vel, age=2.0)
    assert wait_until(lambda: "stamped 2.0" in node.log(), 3.0), node.log()


def test_a_publisher_of_the_other_type_is_named_once(rcl, emu, participant,
                                                     start_node2) -> None:
    node = start_node2(emu.path, "--ros-args", "-p", "enable_stamped_cmd_vel:=false")
    up(node, emu)
    stamped = twist_publisher(participant, stamped=True)
    assert wait_until(lambda: "enable_stamped_cmd_vel:=true" in node.log(), 5.0), node.log()
    assert "/mctrl_commander sends geometry_msgs/msg/TwistStamped" in node.log()
    # two more diagnostics periods, in which nothing more is said
    assert holds_for(lambda: node.log().count("enable_stamped_cmd_vel:=true") == 1, 2.5)
    participant.destroy_publisher(stamped)


def test_a_plain_twist_on_a_stamped_node_is_named(emu, participant, start_node2) -> None:
    node = start_node2(emu.path, "--ros-args", "-p", "enable_stamped_cmd_vel:=true")
    up(node, emu)
    twist_publisher(participant, stamped=False)
    assert wait_until(lambda: "enable_stamped_cmd_vel:=false" in node.log(), 5.0), node.log()


def test_the_stamped_default_follows_the_distribution() -> None:
    from mctrl_node.common.parameters import stamped_by_default
    assert (stamped_by_default("jazzy"), stamped_by_default("humble")) == (False, False)
    assert (stamped_by_default("kilted"), stamped_by_default("rolling")) == (True, True)
    assert stamped_by_default() is (os.environ["ROS_DISTRO"] == "kilted")
