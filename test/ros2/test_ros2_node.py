"""The ROS 2 node against the emulator, started as `ros2 run MCtrlNode MCtrlNode` does."""
from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

from helpers import holds_for, send_until, wait_until
from mctrl_node.core import protocol as p
from processes import up
from ros2_helpers import Recorder, command_publisher, drive_until, reader_matched
from ros_messages import cmd
from wire import frames_in_window, frames_since, sides_since

FORWARD_100 = "66 AA 0B 03 05 00 64 00 64 00 00 00 00 EB"
STOP = "66 AA 0B 03 00 00 00 00 00 00 00 00 00 1E"


def test_one_command_one_frame_at_once_then_the_timeout_stops(rcl, emu, start_node2) -> None:
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p", "rate:=1.0")
    up(node, emu, pub)
    assert reader_matched(node, pub), node.log()       # before a command is timed
    assert set(frames_since(emu, 0)) == {STOP}         # stops until a command comes
    t0 = time.monotonic()
    cmd(pub, (100, 100), (101, 100))
    assert emu.wait_for(lambda: FORWARD_100 in frames_since(emu, t0), 3.0)
    t_cmd = next(r.time for r in emu.received_since(t0) if r.command.left_rpm == 100)
    assert t_cmd - t0 < 0.5        # on arrival, not at the 1 s keepalive tick
    assert emu.wait_for(lambda: frames_since(emu, t_cmd)[-1] == STOP, 3.0)
    t_stop = next(r.time for r in emu.received_since(0.0) if r.time > t_cmd and r.command.is_stop)
    assert 0.4 <= t_stop - t_cmd <= 1.0               # ~cmd_timeout 0.5 s


def test_keepalive_at_10_hz_without_any_command(emu, start_node2) -> None:
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu)
    t0 = time.monotonic()
    frames = frames_in_window(emu, t0 + 0.5, 2.0)             # past what start-up wrote
    assert {(r.command.left_rpm, r.command.right_rpm) for r in frames} == {(0, 0)}
    assert 10 <= len(frames) <= 30, len(frames)               # 10 Hz: 20 in 2 s
    assert emu.firmware.watchdog_trips == 0


@pytest.mark.parametrize("dirs,wire", [(("1", "1"), (300, -200)), (("-1", "1"), (-300, -200)),
                                       (("1", "0"), (300, 200)), (("0", "-1"), (-300, 200))])
def test_sides_and_direction_arguments(rcl, emu, start_node2, dirs, wire) -> None:
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", *dirs)
    up(node, emu, pub)
    t0 = time.monotonic()
    assert send_until(lambda: cmd(pub, (100, 300), (101, -200)),
                      lambda: wire in sides_since(emu, t0))


def test_feedback_reaches_every_topic(rcl, emu, start_node2) -> None:
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
    from tf2_msgs.msg import TFMessage

    from dgvmsg.msg import EncounterV
    topics = {"/DriverEncounterS": EncounterV, "/odom": Odometry,
              "/joint_states": JointState, "/battery": BatteryState, "/tf": TFMessage,
              "/temperature": Temperature, "/humidity": RelativeHumidity}
    rec = {t: Recorder(rcl, cls, t) for t, cls in topics.items()}
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1")
    try:
        up(node, emu, pub)
        drive_until(emu, pub, 600)
        for r in rec.values():
            r.wait(2, 15.0)
        enc = rec["/DriverEncounterS"].snapshot()[-1]
        assert [e.devadd for e in enc.cnt] == [100, 101, 102, 103]
        assert all(e.header.frame_id == "base_link" and e.driv_status == 0 for e in enc.cnt)
        assert all(e.now == e.header.stamp for e in enc.cnt)
        fw = emu.firmware.encoders
        assert all(abs(p.encoder_delta(fw[i], e.encounter)) < 200 for i, e in enumerate(enc.cnt))
        odom = rec["/odom"].snapshot()[-1]
        assert odom.header.frame_id == "odom" and odom.child_frame_id == "base_link"
        cov = list(odom.pose.covariance)
        assert 0 < cov[0] < 1e10 and cov[14] == cov[21] == cov[28] == 1e6   # x; z roll pitch
        assert list(odom.twist.covariance)[7] > 0                            # vy, measured 0
        assert wait_until(lambda: rec["/odom"].snapshot()[-1].pose.pose.position.x > 0.01, 5.0)
        joints = rec["/joint_states"].snapshot()[-1]
        assert list(joints.name) == ["front_left_wheel_joint", "front_right_wheel_joint",
                                     "rear_left_wheel_joint", "rear_right_wheel_joint"]
        tf = rec["/tf"].snapshot()[-1].transforms[0]
        assert (tf.header.frame_id, tf.child_frame_id) == ("odom", "base_link")
        bat = rec["/battery"].snapshot()[-1]
        assert 0 < bat.percentage <= 1 and bat.present and bat.voltage > 0
        assert bat.power_supply_technology == BatteryState.POWER_SUPPLY_TECHNOLOGY_LION
        assert rec["/temperature"].snapshot()[-1].temperature == float(
            emu.firmware.temperature)
        assert 0 < rec["/humidity"].snapshot()[-1].relative_humidity <= 1
    finally:
        for r in rec.values():
            r.close()


def test_flags_are_transient_local_and_sensors_reach_best_effort(rcl, emu,
                                                                start_node2) -> None:
    from rclpy.qos import qos_profile_sensor_data
    from std_msgs.msg import Bool

    from dgvmsg.msg import EncounterV
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu)
    enc = Recorder(rcl, EncounterV, "/DriverEncounterS", qos_profile_sensor_data)
    try:
        enc.wait(3, 15.0)                     # the flags went out with the first frame
        late = {t: Recorder(rcl, Bool, t, _latched()) for t in
                ("/bumper/front", "/bumper/rear", "/rc_override")}
        for r in late.values():
            assert r.wait(1, 10.0)[0].data is False     # a late subscriber gets the value
            r.close()
    finally:
        enc.close()


def _latched():
    from mctrl_node.ros2 import qos
    return qos.LATCHED


def test_stop_frame_last_on_every_exit_signal(rcl, emu, start_node2) -> None:
    pub = command_publisher(rcl)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p",
                           "cmd_timeout:=0.0")
        up(node, emu, pub)
        rpm = 100 + sig
        t0 = drive_until(emu, pub, rpm)
        status = node.stop(sig)
        frames = sides_since(emu, t0)
        last_drive = max(i for i, f in enumerate(frames) if f == (rpm, rpm))
        assert status == 0, node.log()
        assert frames[last_drive + 1:] and set(frames[last_drive + 1:]) == {(0, 0)}
        assert emu.last_command().is_stop
        n = len(emu.received)
        assert holds_for(lambda: len(emu.received) == n, 0.3)   # nothing after the stop
        assert "stop frame sent" in node.log()


def blocked_signals(pid: int, tid: int) -> set:
    """The signals thread ``tid`` of process ``pid`` blocks (its SigBlk mask)."""
    with open("/proc/{}/task/{}/status".format(pid, tid)) as status:
        mask = next(line for line in status if line.startswith("SigBlk:"))
    bits = int(mask.split()[1], 16)
    return {n for n in range(1, 65) if bits >> (n - 1) & 1}


@pytest.mark.parametrize("ros", [(), ("--ros-args", "-p", "managed:=true")])
def test_no_thread_but_the_main_one_can_take_an_exit_signal(emu, start_node2, ros) -> None:
    """A thread that does not block SIGTERM takes it and dies of it with the node (no
    stop frame); numpy's BLAS pool, started as the messages are imported, once did."""
    from mctrl_node.common.signals import EXIT_SIGNALS
    node = start_node2(emu.path, "115200", "1", "1", *ros)
    ready = "managed node: unconfigured" if ros else "keepalive"
    assert wait_until(lambda: ready in node.log(), 20.0), node.log()
    pid = node.proc.pid
    threads = [int(t) for t in os.listdir("/proc/{}/task".format(pid)) if int(t) != pid]
    assert threads
    open_to = {t: EXIT_SIGNALS - blocked_signals(pid, t) for t in threads}
    assert not any(open_to.values()), open_to
    assert node.stop(signal.SIGTERM) == 0, node.log()


def test_bad_arguments_exit_2_with_one_line(emu) -> None:
    for args in (["/dev/null", "fast"], [emu.path, "115200", "2"],
                 [emu.path, "--ros-args", "-p", "rate:=-1.0"],
                 [emu.path, "--ros-args", "-p", "rate:=fast"],
                 [emu.path, "--ros-args", "-p", "idle_mode:=float"],
                 [emu.path, "--ros-args", "--bogus"], [emu.path, "--ros-args", "-r"],
                 [emu.path, "--ros-args", "-p", "rate"]):
        out = subprocess.run(["MCtrlNode"] + args, capture_output=True, text=True, timeout=60)
        assert out.returncode == 2, (args, out.stdout, out.stderr)
        lines = [ln for ln in out.stderr.splitlines() if ln.startswith("MCtrlNode: ")]
        assert len(lines) == 1 and "usage: ros2 run MCtrlNode MCtrlNode" in lines[0], out.stderr
        assert "Traceback" not in out.stderr


def test_help() -> None:
    out = subprocess.run(["MCtrlNode", "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.startswith("usage: ros2 run MCtrlNode")


def test_second_driver_on_the_same_port_exits_1_and_the_first_drives_on(rcl, emu,
                                                                        start_node2) -> None:
    pub = command_publisher(rcl)
    first = start_node2(emu.path, "115200", "1", "1")
    up(first, emu, pub)
    second = subprocess.run(["MCtrlNode", emu.path, "115200", "1", "1"], capture_output=True,
                            text=True, timeout=60)
    assert second.returncode == 1
    assert "in use by another program" in second.stderr
    drive_until(emu, pub, 250)           # the first one still obeys
    assert first.proc.poll() is None


def test_warns_when_rc_takes_over_or_a_driver_is_lost(emu, start_node2) -> None:
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu)
    emu.firmware.set_rc(True)
    assert wait_until(lambda: "RC transmitter has control of the chassis" in node.log(), 5.0)
    emu.firmware.set_reported(comm1=0b1000)
    assert wait_until(lambda: "RB lost communication" in node.log(), 5.0), node.log()


def test_two_chassis_in_two_namespaces(rcl, tmp_path, start_node2) -> None:
    """What mctrl.launch.xml's namespace:= and frame_prefix:= set, on the command line."""
    from nav_msgs.msg import Odometry

    from mctrl_node.sim import emulator
    emus = [emulator.Emulator(link_path=str(tmp_path / "tty{}".format(i))).start()
            for i in (1, 2)]
    try:
        for i, e in enumerate(emus, 1):
            start_node2(e.path, "--ros-args", "-r", "__ns:=/robot{}".format(i),
                        "-p", "odom_frame:=robot{}/odom".format(i),
                        "-p", "base_frame:=robot{}/base_link".format(i))
        pub = command_publisher(rcl, "/robot1/CtrlCmd")
        odom2 = Recorder(rcl, Odometry, "/robot2/odom")
        for e in emus:
            assert e.wait_for(lambda: len(e.received) > 0, 30.0)
        assert wait_until(lambda: pub.get_subscription_count() > 0, 15.0)
        t0 = drive_until(emus[0], pub, 400)
        assert all(c.left_rpm == 0 for c in emus[1].commands_since(t0))
        o2 = odom2.wait(1, 10.0)[-1]
        assert (o2.header.frame_id, o2.child_frame_id) == ("robot2/odom", "robot2/base_link")
        odom2.close()
    finally:
        for e in emus:
            e.stop()


def test_port_and_baud_as_parameters_and_claimed_before_the_node(rcl, emu, start_node2) -> None:
    pub = command_publisher(rcl)
    first = start_node2("--ros-args", "-p", "port:=" + emu.path, "-p", "baud:=115200")
    up(first, emu, pub)
    drive_until(emu, pub, 150)
    second = subprocess.run(["MCtrlNode", "--ros-args", "-p", "port:=" + emu.path],
                            capture_output=True, text=True, timeout=60)
    assert second.returncode == 1 and "in use by another program" in second.stderr
    assert first.proc.poll() is None


def test_nothing_is_published_while_nobody_subscribes(rcl) -> None:
    """The node's own state publisher on a real rclpy node: frames with no subscription
    call no per-frame publisher's ``publish`` (the flags, latched, go out on a change
    whoever reads); once a subscription has matched, the next frame reaches it."""
    import rclpy
    from nav_msgs.msg import Odometry

    from mctrl_node.common import messages, topics
    from mctrl_node.core.kinematics import Geometry
    from mctrl_node.core.odometry import Odometry as EncoderOdometry
    from mctrl_node.core.settings import Settings
    from mctrl_node.ros2.state import StatePublisher
    node = rclpy.create_node("state_under_test", context=rcl.context)
    try:
        odometry = EncoderOdometry(Geometry())
        feed = StatePublisher(node, Settings())
        sent = {name: 0 for name in feed.topics}
        for name, pub in feed.topics.items():
            def counting(msg, name=name, publish=pub.publish) -> None:
                sent[name] += 1
                publish(msg)
            pub.publish = counting
        stamp = node.get_clock().now().nanoseconds
        for k in range(5):
            fb = p.make_feedback((10 * k,) * 4)
            feed.on_frame(fb, 0.05 * k, stamp, odometry.update(fb.encoders, 0.05 * k))
        flags = {name for name, _ in messages.FLAGS}
        assert {n: c for n, c in sent.items() if c and n not in flags} == {}
        assert len(sent) - len(flags) >= 6                    # it counted every topic
        late = Recorder(rcl, Odometry, "/odom")
        assert wait_until(lambda: feed.topics[topics.ODOM].get_subscription_count() > 0, 10.0)
        fb = p.make_feedback((60,) * 4)
        feed.on_frame(fb, 0.3, stamp, odometry.update(fb.encoders, 0.3))
        assert sent[topics.ODOM] == 1
        assert late.wait(1, 10.0)[-1].pose.pose.position.x > 0  # counted on meanwhile
        late.close()
    finally:
        node.destroy_node()


def test_a_subscriber_that_comes_later_gets_the_next_frame(rcl, emu, start_node2) -> None:
    """A subscriber that comes to a running node gets data at once, on every per-frame
    topic (that nothing went out before it: the test above)."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from tf2_msgs.msg import TFMessage

    from dgvmsg.msg import EncounterV
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu)
    for topic, cls in (("/tf", TFMessage), ("/odom", Odometry), ("/joint_states", JointState),
                       ("/DriverEncounterS", EncounterV)):
        late = Recorder(rcl, cls, topic)
        late.wait(1, 10.0)
        late.close()
