"""The ros2_control path against the emulator: JointState wheel commands as the
topic-based hardware interface publishes them, the node's parameters in control mode,
and launch/control.launch.xml checked statically (no ros2_control wheels here)."""
from __future__ import annotations

import math
import os
import subprocess
import time
import xml.etree.ElementTree as ET

import yaml

from helpers import ROOT, holds_for, send_until, wait_until
from mctrl_node.common import parameters
from mctrl_node.core import control, joints
from mctrl_node.core.settings import Settings
from processes import subscribers, up
from ros2_helpers import call
from wire import sides_since

NAMES = list(Settings().joint_names)                # LF RF LB RB
LAUNCH = os.path.join(ROOT, "launch", "control.launch.xml")
CONTROLLERS = os.path.join(ROOT, "config", "diff_drive.ros2.yaml")
CONFIG = os.path.join(ROOT, "config", "mctrl.ros2.yaml")


def joint_publisher(rcl, topic: str = "/joint_commands"):
    """As JointStateTopicSystem's: sensor_msgs/JointState, QoS keep last 1, reliable."""
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import JointState
    return rcl.node.create_publisher(JointState, topic, QoSProfile(depth=1))


def send(rcl, pub, velocities, names=NAMES) -> None:
    """One command as the interface's write() fills it: every joint, velocity only."""
    from sensor_msgs.msg import JointState
    msg = JointState(name=list(names), velocity=[float(v) for v in velocities])
    msg.header.stamp = rcl.node.get_clock().now().to_msg()
    pub.publish(msg)


def rpm(rad_s: float) -> int:
    return round(joints.motor_rpm(rad_s, Settings().gear_ratio))


def test_wheel_velocities_drive_each_side_at_its_rpm_then_the_timeout_stops(rcl, emu,
                                                                             start_node2):
    pub = joint_publisher(rcl)
    node = start_node2(emu.path, "--ros-args", "-p", "max_linear_acceleration:=0.0",
                       "-p", "max_angular_acceleration:=0.0")
    up(node, emu, pub)
    t0 = time.monotonic()
    want = (rpm(2.0), rpm(-1.0))                    # a left turn on the spot, nearly
    assert send_until(lambda: send(rcl, pub, [2.0, -1.0, 2.0, -1.0]),
                      lambda: want in sides_since(emu, t0)), sides_since(emu, t0)[-5:]
    t1 = next(r.time for r in emu.received_since(0.0)
              if r.time >= t0 and (r.command.left_rpm, r.command.right_rpm) == want)
    assert emu.wait_for(lambda: emu.last_command().is_stop, 3.0)   # cmd_timeout 0.5 s
    t_stop = next(r.time for r in emu.received_since(0.0) if r.time > t1 and r.command.is_stop)
    assert 0.3 <= t_stop - t1 <= 1.2


def test_a_steady_cruise_goes_on_while_commands_come_every_cycle(rcl, emu, start_node2):
    pub = joint_publisher(rcl)
    node = start_node2(emu.path, "--ros-args", "-p", "max_linear_acceleration:=0.0")
    up(node, emu, pub)
    t0 = time.monotonic()
    with_threshold_minus_one = [3.0] * 4            # the same value every 20 ms
    assert send_until(lambda: send(rcl, pub, with_threshold_minus_one),
                      lambda: (rpm(3.0), rpm(3.0)) in sides_since(emu, t0))
    t1 = time.monotonic()
    end = t1 + 1.5                                  # three command timeouts
    while time.monotonic() < end:
        send(rcl, pub, with_threshold_minus_one)
        time.sleep(0.02)   # pacing: controller_manager's 50 Hz cycle
    assert set(sides_since(emu, t1 + 0.1)) == {(rpm(3.0), rpm(3.0))}


def test_limits_nan_and_disagreeing_sides(rcl, emu, start_node2) -> None:
    pub = joint_publisher(rcl)
    node = start_node2(emu.path, "--ros-args", "-p", "max_linear_acceleration:=0.0",
                       "-p", "max_rpm:=500", "-p", "max_linear_velocity:=0.0")
    up(node, emu, pub)
    t0 = time.monotonic()
    assert send_until(lambda: send(rcl, pub, [50.0] * 4),    # 7640 RPM asked
                      lambda: (500, 500) in sides_since(emu, t0))
    assert max(max(s) for s in sides_since(emu, t0)) == 500  # max_rpm holds it
    t1 = time.monotonic()
    for _ in range(5):
        send(rcl, pub, [math.nan, 1.0, 1.0, 1.0])
    assert wait_until(lambda: "non-finite" in node.log(), 5.0)
    assert holds_for(lambda: all(s[0] <= 500 for s in sides_since(emu, t1)), 0.2)
    t2 = time.monotonic()
    assert send_until(lambda: send(rcl, pub, [1.0, 1.0, 1.2, 1.0]),
                      lambda: (rpm(1.1), rpm(1.0)) in sides_since(emu, t2))
    assert "the left wheels differ" in node.log()            # the mean, with a warning


def test_the_motors_switch_holds_for_joint_commands_too(rcl, emu, start_node2) -> None:
    from std_srvs.srv import SetBool
    pub = joint_publisher(rcl)
    node = start_node2(emu.path)
    up(node, emu, pub)
    assert call(rcl, SetBool, "/MCtrlNode/set_motors_enabled", SetBool.Request(data=False)).success
    t0 = time.monotonic()
    for _ in range(5):
        send(rcl, pub, [3.0] * 4)
        time.sleep(0.05)   # pacing: a commander at 20 Hz
    assert all(s == (0, 0) for s in sides_since(emu, t0))
    assert wait_until(lambda: "joint_commands ignored: motors are disabled" in node.log(), 5.0)


# --- control mode: the launch file's command lines ----------------------------------------
def launch_nodes() -> dict:
    """Each <node> of control.launch.xml by its name: pkg, exec, args, params."""
    out = {}
    for el in ET.parse(LAUNCH).getroot().iter("node"):
        out[el.get("name")] = el
    return out


def test_the_launch_file_starts_what_ros2_control_needs() -> None:
    nodes = launch_nodes()
    assert {(n.get("pkg"), n.get("exec")) for n in nodes.values()} == {
        ("MCtrlNode", "MCtrlNode"), ("robot_state_publisher", "robot_state_publisher"),
        ("controller_manager", "ros2_control_node"), ("controller_manager", "spawner")}
    spawned = {n.get("args").split()[0] for n in nodes.values() if n.get("exec") == "spawner"}
    manager = yaml.safe_load(open(CONTROLLERS))["/**/controller_manager"]["ros__parameters"]
    assert spawned == {k for k, v in manager.items() if isinstance(v, dict)} == {
        control.CONTROLLER, control.BROADCASTER}
    args = {a.get("name") for a in ET.parse(LAUNCH).getroot().iter("arg")}
    used: set = set()
    for el in ET.parse(LAUNCH).getroot().iter():
        for value in list(el.attrib.values()):
            used.update(part.split(")")[0] for part in value.split("$(var ")[1:])
    assert used <= args, used - args
    rsp = nodes["robot_state_publisher"]
    description = next(p for p in rsp.iter("param") if p.get("name") == "robot_description")
    assert "mctrl-tool urdf --ros2-control" in description.get("value")


def test_the_model_the_launch_file_makes_has_the_block() -> None:
    out = subprocess.run(["mctrl-tool", "urdf", "--ros2-control", "--config", CONFIG,
                          "--node=robot1/MCtrlNode"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    block = ET.fromstring(out.stdout).find("ros2_control")
    topics = {p.get("name"): p.text for p in block.find("hardware").findall("param")}
    assert topics["joint_commands_topic"] == "/robot1/joint_commands"


def test_in_control_mode_the_node_leaves_odometry_and_tf_to_the_controller(
        rcl, emu, start_node2, tmp_path) -> None:
    """The node as launch_ros starts it from control.launch.xml: both files, then the
    port, and it drives from joint_commands with no odom or /tf of its own."""
    from sensor_msgs.msg import JointState

    from ros2_helpers import Recorder
    port = tmp_path / "launch_params_port"
    port.write_text(yaml.dump({"/MCtrlNode": {"ros__parameters": {"port": emu.path}}}))
    line = ["--ros-args", "-r", "__node:=MCtrlNode", "--params-file", CONFIG,
            "--params-file", CONTROLLERS, "--params-file", str(port)]
    assert parameters.RosArguments(line[1:]).parameters()["publish_odom"] is False
    states = Recorder(rcl, JointState, "/joint_states")
    pub = joint_publisher(rcl)
    node = start_node2(*line)
    up(node, emu, pub)
    states.wait(3)                                           # what the hardware reads
    for topic in ("/odom", "/tf"):
        assert rcl.node.get_publishers_info_by_topic(topic) == [], topic
    t0 = time.monotonic()
    assert send_until(lambda: send(rcl, pub, [2.0] * 4),
                      lambda: any(s[0] > 0 for s in sides_since(emu, t0)))
    assert "unknown parameter" not in node.log()
    states.close()
    assert subscribers(pub) == 1
