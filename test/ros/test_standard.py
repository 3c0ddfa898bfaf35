"""Beyond the vendor: cmd_vel, odometry, limits, state topics, diagnostics, services."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Tuple

import pytest

from helpers import (
    ROOT,
    NodeProcess,
    StalledSubscriber,
    holds_for,
    send_until,
    sides_since,
    twist,
    up,
    wait_until,
)
from mctrl_node.core import kinematics
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator, harness

GEO = kinematics.Geometry()


class Latest:
    """Subscribes a topic and keeps every message (bounded) for assertions."""

    def __init__(self, rospy, topic: str, cls) -> None:
        self.msgs: List = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, m) -> None:
        with self._lock:
            self.msgs.append(m)
            del self.msgs[:-500]

    @property
    def last(self):
        with self._lock:
            return self.msgs[-1] if self.msgs else None

    def clear(self) -> None:
        with self._lock:
            self.msgs.clear()

    def close(self) -> None:
        self.sub.unregister()


def drive_for(pub, v: float, w: float, seconds: float, rate: float = 20.0) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        pub.publish(twist(v, w))
        time.sleep(1.0 / rate)   # pacing: a commander at ``rate`` Hz


def yaw(q) -> float:
    return 2.0 * math.atan2(q.z, q.w)


def angle_diff(a: float, b: float) -> float:
    return math.atan2(math.sin(a - b), math.cos(a - b))


# --- odometry on a 2 m square, with an encoder wrap in the middle --------------------------
@pytest.fixture(scope="module")
def square_run(rosclient, roscore, tmp_path_factory, cmd_vel):
    """Drive a 2 m square through cmd_vel while rosbag records; returns what happened
    (everything it started is stopped again before the tests look at it)."""
    from nav_msgs.msg import Odometry
    tmp = tmp_path_factory.mktemp("square")
    start = 2 ** 32 - 1500                       # the counts wrap after 1.5 m
    emu = emulator.Emulator(link_path=str(tmp / "tty"), encoders=(start,) * 4).start()
    xmlrpc_delete(roscore)
    node = NodeProcess(harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200",
                                      "1", "1"], roscore.env(), str(tmp / "node.log")),
                       str(tmp / "node.log"))
    rec = odom = None
    bag = str(tmp / "square.bag")
    try:
        # Everything subscribes once the node's publishers are registered: no subscriber
        # meets the node half-way through its start.
        up(node, emu, cmd_vel)
        rec = subprocess.Popen(["rosbag", "record", "-O", bag] + list(RECORDED), env=roscore.env(),
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
        odom = Latest(rosclient, "/odom", Odometry)
        assert wait_until(lambda: odom.last is not None, 20.0), (
            "no /odom in 20 s; the master's /odom publishers: {}; the node's log:\n{}".format(
                graph(roscore, "/odom", PUBLISHERS), node.log()))
        assert wait_until(lambda: all(any(n.startswith("/record") for n in
                                          graph(roscore, t, SUBSCRIBERS)) for t in RECORDED),
                          20.0), "rosbag record did not subscribe"
        for _ in range(4):
            drive_for(cmd_vel, 0.5, 0.0, 4.0)     # 2 m (ramps at 1 m/s^2 take a little)
            drive_for(cmd_vel, 0.0, 0.0, 0.6)
            drive_for(cmd_vel, 0.0, 1.0, math.pi / 2)
            drive_for(cmd_vel, 0.0, 0.0, 0.6)
        assert wait_until(lambda: emu.firmware.rpm == [0.0, 0.0], 5.0)
        # odometry has the last of the travel once its encoders report standing still
        assert wait_until(lambda: odom.last.twist.twist.linear.x == 0.0
                          and odom.last.twist.twist.angular.z == 0.0, 5.0)
        return {"pose": emu.firmware.pose, "encoders": emu.firmware.encoders,
                "odom": odom.last, "bag": bag,
                "start": start, "tmp": tmp}
    finally:
        if odom is not None:
            odom.close()
        if rec is not None:                       # SIGINT closes the bag
            os.killpg(rec.pid, signal.SIGINT)
            rec.wait(20)
        node.stop()
        emu.stop()


RECORDED = ("/odom", "/joint_states", "/battery", "/tf")
PUBLISHERS, SUBSCRIBERS = 0, 1


def graph(roscore, topic: str, kind: int) -> List[str]:
    """The nodes the master lists as publishers or subscribers of ``topic``."""
    import xmlrpc.client
    master: Any = xmlrpc.client.ServerProxy(roscore.uri)
    state = master.getSystemState("/mctrl_test")[2]
    return [n for name, nodes in state[kind] if name == topic for n in nodes]


def xmlrpc_delete(roscore) -> None:
    import xmlrpc.client
    xmlrpc.client.ServerProxy(roscore.uri).deleteParam("/mctrl_test", "/MCtrlNode")


def test_square_odometry_matches_the_emulators_truth(square_run) -> None:
    truth, o = square_run["pose"], square_run["odom"]
    pos = o.pose.pose.position
    err_xy = math.hypot(pos.x - truth.x, pos.y - truth.y)
    err_th = abs(angle_diff(yaw(o.pose.pose.orientation), truth.theta))
    print("square: odom ({:.4f}, {:.4f}, {:.4f}) truth ({:.4f}, {:.4f}, {:.4f}) "
          "error {:.4f} m {:.4f} rad".format(pos.x, pos.y, yaw(o.pose.pose.orientation),
                                             truth.x, truth.y, truth.theta, err_xy, err_th))
    assert err_xy < 0.01 and err_th < 0.03
    # it really was a closed tour of several metres that wrapped the counters
    assert math.hypot(truth.x, truth.y) < 0.5 and abs(angle_diff(truth.theta, 0.0)) < 0.3
    travelled = (square_run["encoders"][1] - square_run["start"]) % 2 ** 32
    assert travelled > 7000
    assert square_run["encoders"][1] < square_run["start"]   # wrapped past 2^32


def test_plot_of_the_recorded_bag(square_run) -> None:
    out = str(square_run["tmp"] / "run.png")
    res = subprocess.run([sys.executable,
                          os.path.join(ROOT, "scripts", "mctrl-tool"), "plot",
                          square_run["bag"], "-o", out], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(out) > 20000
    assert "path" in res.stdout and "odom" in res.stdout
    length = float(res.stdout.split("path ")[1].split(" m")[0])
    assert 7.0 < length < 9.0


def test_both_bag_readers_read_the_same(square_run) -> None:
    """rosbags (Python >= 3.10) and ROS's rosbag (Noetic's 3.8) give plot the same data."""
    from mctrl_node.tools import plot
    topics = ("/odom", "/joint_states", "/battery")
    readers = []
    for name in ("load_with_rosbags", "load_with_rosbag"):
        try:
            readers.append(getattr(plot, name)(square_run["bag"], topics))
        except ImportError:
            continue           # rosbags is not there on Python 3.8: rosbag alone
    assert readers
    for data in readers:
        assert len(data["/odom"]) > 100 and data["/battery"]
    for d in readers:
        assert [m.pose.pose.position.x for _, m in d["/odom"]] == \
            [m.pose.pose.position.x for _, m in readers[0]["/odom"]]
        assert [t for t, _ in d["/odom"]] == pytest.approx([t for t, _ in readers[0]["/odom"]],
                                                           abs=1e-6)
    assert len(readers) == (2 if sys.version_info >= (3, 10) else 1)


def test_tf_and_joint_states_follow_the_odometry(square_run) -> None:
    """Every odom message has its odom -> base_link transform with the same stamp and
    pose on /tf, and joint_states names the four wheels that turned."""
    import rosbag
    odom, tf, joints = {}, {}, []
    with rosbag.Bag(square_run["bag"]) as bag:
        for topic, m, _t in bag.read_messages(topics=["/odom", "/tf", "/joint_states"]):
            if topic == "/odom":
                odom[m.header.stamp.to_nsec()] = m.pose.pose
            elif topic == "/tf":
                for t in m.transforms:
                    assert (t.header.frame_id, t.child_frame_id) == ("odom", "base_link")
                    tf[t.header.stamp.to_nsec()] = t.transform
            else:
                joints.append(m)
    # rosbag subscribes its topics one by one: compare while it recorded both
    lo, hi = max(min(odom), min(tf)), min(max(odom), max(tf))
    both = {k for k in odom if lo <= k <= hi}
    assert len(both) > 100 and both == {k for k in tf if lo <= k <= hi}
    for stamp in both:
        pose, t = odom[stamp], tf[stamp]
        assert (t.translation.x, t.translation.y) == (pose.position.x, pose.position.y)
        assert (t.rotation.z, t.rotation.w) == (pose.orientation.z, pose.orientation.w)
    assert len(joints) > 100
    assert joints[-1].name == ["front_left_wheel_joint", "front_right_wheel_joint",
                               "rear_left_wheel_joint", "rear_right_wheel_joint"]
    assert all(abs(x) > 10.0 for x in joints[-1].position)   # rad: metres of travel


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
    frames = [(r.time, r.command.left_rpm) for r in emu.received if r.time >= t0]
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
    t_stop = next(r.time for r in emu.received if r.time > t_cmd and r.command.is_stop)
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


# --- services and idle modes ----------------------------------------------------------------
def call(roscore, service: str, *args: str) -> str:
    out = subprocess.run(["rosservice", "call", service] + list(args), env=roscore.env(),
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    return out.stdout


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
    assert all(c.left_state == p.MOTOR_FREE and c.left_rpm == 0
               for c in emu.commands_since(t1 + 0.1))
    call(roscore, "/MCtrlNode/set_motors_enabled", "true")
    t2 = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t2)) >= 4, 3.0)
    assert set(sides_since(emu, t2)) == {(0, 0)}   # no stale command resumes
    cmd_vel.publish(twist(0.2, 0.0))
    assert emu.wait_for(lambda: emu.last_command().left_rpm > 0, 3.0)
    assert any(c.left_rpm > 0 for c in emu.commands_since(t0))


def test_reset_odometry(roscore, emu, start_node, cmd_vel, rosclient) -> None:
    from nav_msgs.msg import Odometry
    odom = Latest(rosclient, "/odom", Odometry)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu, cmd_vel)
        drive_for(cmd_vel, 0.5, 0.0, 1.0)
        assert wait_until(lambda: odom.last is not None
                          and odom.last.pose.pose.position.x > 0.2, 3.0)
        assert emu.wait_for(lambda: emu.firmware.rpm == [0.0, 0.0], 3.0)
        call(roscore, "/MCtrlNode/reset_odometry")
        odom.clear()
        assert wait_until(lambda: odom.last is not None, 3.0)
        assert abs(odom.last.pose.pose.position.x) < 0.005
    finally:
        odom.close()


def test_unknown_parameters_are_warned(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_wheel_seperation:=0.4", "_rate:=12")
    up(node, emu)
    assert wait_until(lambda: "unknown parameter ~wheel_seperation" in node.log(), 5.0)
    assert "~rate" not in node.log()


# --- state topics and diagnostics -------------------------------------------------------------
class Diag:
    def __init__(self, rosclient) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        self.latest: Dict[str, Tuple[float, Any]] = {}
        self._lock = threading.Lock()
        self.sub = rosclient.Subscriber("/diagnostics", DiagnosticArray, self._cb, queue_size=50)

    def _cb(self, m) -> None:
        with self._lock:
            for s in m.status:
                self.latest[s.name] = (time.monotonic(), s)

    def status(self, name: str):
        with self._lock:
            item = self.latest.get("MCtrlNode: " + name)
        return None if item is None else item[1]

    def level(self, name: str) -> Optional[int]:
        s = self.status(name)
        return None if s is None else s.level

    def value(self, name: str, key: str) -> Optional[str]:
        s = self.status(name)
        return None if s is None else {kv.key: kv.value for kv in s.values}.get(key)


def test_state_topics_and_diagnostic_levels(roscore, emu, start_node, rosclient) -> None:
    from sensor_msgs.msg import BatteryState, RelativeHumidity, Temperature
    from std_msgs.msg import Bool
    subs = {name: Latest(rosclient, "/" + name, cls) for name, cls in (
        ("battery", BatteryState), ("temperature", Temperature), ("humidity", RelativeHumidity),
        ("bumper/front", Bool), ("bumper/rear", Bool), ("rc_override", Bool))}
    diag = Diag(rosclient)
    try:
        emu.firmware.set_reported(soc=55, voltage_raw=377, current_raw=-230, cycles=42,
                                  temperature=-3, humidity=64)
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: subs["battery"].last is not None and
                          diag.level("battery") is not None, 5.0)
        b = subs["battery"].last
        assert b.percentage == pytest.approx(0.55) and b.voltage == pytest.approx(37.7)
        assert b.current == pytest.approx(-2.3) and b.present and math.isnan(b.charge)
        assert b.power_supply_status == BatteryState.POWER_SUPPLY_STATUS_DISCHARGING
        assert b.power_supply_technology == BatteryState.POWER_SUPPLY_TECHNOLOGY_LION
        assert b.design_capacity == pytest.approx(20.0)
        flags = ("bumper/front", "bumper/rear", "rc_override")
        assert wait_until(lambda: all(subs[n].last is not None for n in
                                      ("temperature", "humidity") + flags), 3.0)
        assert subs["temperature"].last.temperature == -3.0
        assert subs["humidity"].last.relative_humidity == pytest.approx(0.64)
        assert [subs[n].last.data for n in flags] == [False, False, False]
        assert diag.level("battery") == 0 and diag.value("battery", "cycle count") == "42"

        emu.firmware.set_reported(soc=25, obstacle=p.OBST_FRONT, comm1=p.COMM1_RC | 0b0100,
                                  current_raw=120)
        assert wait_until(lambda: diag.level("battery") == 1, 4.0)
        assert wait_until(lambda: subs["bumper/front"].last.data, 2.0)
        assert wait_until(lambda: subs["rc_override"].last.data, 2.0)
        assert not subs["bumper/rear"].last.data
        assert wait_until(lambda: diag.level("motor drivers") == 2, 3.0)
        assert "LB" in diag.status("motor drivers").message
        assert diag.level("RC override") == 1 and diag.level("bumpers") == 1
        assert wait_until(lambda: subs["battery"].last.power_supply_status ==
                          BatteryState.POWER_SUPPLY_STATUS_CHARGING, 3.0)
        emu.firmware.set_reported(soc=10)
        assert wait_until(lambda: diag.level("battery") == 2, 4.0)
        # latched flags: a late subscriber gets the current state at once
        late = rosclient.wait_for_message("/bumper/front", Bool, 5.0)
        assert late.data

        emu.firmware.set_reported(comm2=p.COMM2_SENSOR1 | p.COMM2_BMS)
        assert wait_until(lambda: diag.level("BMS and sensors") == 1, 4.0)
        assert wait_until(lambda: not subs["battery"].last.present, 3.0)
        subs["temperature"].clear()
        assert holds_for(lambda: subs["temperature"].last is None, 1.5)   # sensor lost
        assert not subs["battery"].last.present and math.isnan(subs["battery"].last.voltage)
    finally:
        for s in subs.values():
            s.close()
        diag.sub.unregister()


def test_a_subscriber_that_stops_reading_stalls_nothing(roscore, emu, start_node,
                                                         rosclient) -> None:
    """A paused ``rostopic echo /odom | less``: its messages are missed (and counted),
    every other topic flows on from the same thread."""
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    diag = Diag(rosclient)
    enc = Latest(rosclient, "/DriverEncounterS", EncounterV)
    stalled = None
    missed = lambda: int(diag.value("serial link",  # noqa: E731
                                    "messages missed by subscribers not reading") or -1)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: enc.last is not None and missed() == 0, 10.0)
        stalled = StalledSubscriber(roscore.uri, "/odom", Odometry)
        # Its socket takes a few MB before it is full (~2 MB here; the kernel's buffer
        # tuning decides): frames at ~40x the line rate until the node counts a miss,
        # then the controller's own 50 Hz again.
        emu.faults.silent = True
        burst = p.encode_feedback(p.make_feedback((0, 0, 0, 0))) * 80

        def fed_until_missed() -> bool:
            emu.inject(burst)
            return missed() > 0
        assert wait_until(fed_until_missed, 60.0), node.log()    # it did fill
        emu.faults.silent = False
        seq = enc.last.cnt[0].header.seq
        assert wait_until(lambda: enc.last.cnt[0].header.seq >= seq + 25, 5.0)
        assert diag.level("serial link") == 0
    finally:
        if stalled is not None:
            stalled.close()
        enc.close()
        diag.sub.unregister()


def test_silent_controller_turns_the_link_error_within_1_s(roscore, emu, start_node,
                                                            rosclient) -> None:
    diag = Diag(rosclient)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: diag.level("serial link") == 0, 5.0)
        emu.faults.silent = True
        t0 = time.monotonic()
        assert wait_until(lambda: diag.level("serial link") == 2, 3.0)
        assert time.monotonic() - t0 < 1.0
        assert "silent" in diag.status("serial link").message
        n = len(emu.received)
        assert emu.wait_for(lambda: len(emu.received) > n + 3, 2.0)   # commands still sent
        emu.faults.silent = False
        assert wait_until(lambda: diag.level("serial link") == 0, 3.0)
        emu.faults.corrupt_next(3, "length")
        assert wait_until(lambda: diag.value("serial link", "rejected length values")
                          == "0x30 x3", 4.0)
        emu.unplug()                                 # the port goes, then comes back
        assert wait_until(lambda: diag.level("serial link") == 2 and
                          "not open" in diag.status("serial link").message, 3.0)
        emu.replug()                # connected again (WARN: the rejected frames still count)
        assert wait_until(lambda: diag.level("serial link") == 1 and
                          diag.status("serial link").message.startswith("connected"), 5.0)
    finally:
        diag.sub.unregister()


# --- several chassis on one master ------------------------------------------------------------
def test_two_chassis_in_two_namespaces(roscore, tmp_path, rosclient) -> None:
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    emus = [emulator.Emulator(link_path=str(tmp_path / "tty{}".format(i))).start()
            for i in (1, 2)]
    procs = []
    try:
        for i, e in enumerate(emus, 1):
            log = open(str(tmp_path / "launch{}.log".format(i)), "wb")
            procs.append(subprocess.Popen(
                ["roslaunch", "MCtrlNode", "mctrl.launch", "port:=" + e.path,
                 "ns:=robot{}".format(i), "frame_prefix:=robot{}/".format(i)],
                env=roscore.env(), stdout=log, stderr=subprocess.STDOUT,
                start_new_session=True))
            log.close()
        for e in emus:
            assert e.wait_for(lambda: len(e.received) > 0, 30.0)
        pub = rosclient.Publisher("/robot1/cmd_vel", Twist, queue_size=1)
        assert wait_until(lambda: pub.get_num_connections() > 0, 15.0)
        t0 = time.monotonic()
        assert send_until(lambda: pub.publish(twist(0.3, 0.0)),
                          lambda: any(c.left_rpm > 0 for c in emus[0].commands_since(t0)))
        assert all(c.left_rpm == 0 for c in emus[1].commands_since(t0))
        o2 = rosclient.wait_for_message("/robot2/odom", Odometry, 10.0)
        assert o2.header.frame_id == "robot2/odom" and o2.child_frame_id == "robot2/base_link"
        pub.unregister()
    finally:
        for pr in procs:
            os.killpg(pr.pid, signal.SIGINT)
        for pr in procs:
            pr.wait(30)
        for e in emus:
            assert e.last_command().is_stop
            e.stop()


def test_a_subscriber_that_comes_later_gets_the_next_frame(roscore, emu, start_node,
                                                           rosclient) -> None:
    """Nothing is published while nobody subscribes; one who comes gets data at once."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from tf2_msgs.msg import TFMessage

    from dgvmsg.msg import EncounterV
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    for topic, cls in (("/tf", TFMessage), ("/odom", Odometry), ("/joint_states", JointState),
                       ("/DriverEncounterS", EncounterV)):
        assert rosclient.wait_for_message(topic, cls, 10.0) is not None, topic
