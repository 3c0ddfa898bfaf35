"""Odometry, TF and joint_states on a 2 m square driven by cmd_vel (an encoder wrap in
the middle) against the emulator's truth; the recorded bag read both ways and plotted;
~reset_odometry."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys

import pytest

import browser
from helpers import ROOT, wait_until
from mctrl_node.sim import emulator, harness
from processes import NodeProcess, up
from ros1_helpers import (
    PUBLISHERS,
    SUBSCRIBERS,
    Latest,
    angle_diff,
    call,
    drive_for,
    graph,
    xmlrpc_delete,
    yaw,
)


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

RECORDED = ("/odom", "/joint_states", "/battery", "/tf")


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


def test_plot_writes_the_same_look_as_a_page_beside_its_png(square_run) -> None:
    """--html: the run's figure as SVG in a self-contained page, as the commissioning
    report's: opened in a real browser, its panels titled and labelled, nothing loaded."""
    out, page_file = square_run["tmp"] / "run2.png", square_run["tmp"] / "run.html"
    res = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool"), "plot",
                          square_run["bag"], "-o", str(out), "--html", str(page_file)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert out.exists() and "and {}".format(page_file) in res.stdout
    if browser.missing():
        pytest.skip(browser.missing())
    with browser.Chromium() as chromium:
        page = chromium.open(str(page_file))
        labels = page.evaluate("""Array.from(document.querySelectorAll(
            'figure#run svg g[id$="label"] text, figure#run svg g[id$="-title"] text'))
            .map(t => t.textContent)""")
        assert page.requests == [page.url] and not page.console and not page.errors
    for word in ("path from /odom", "x (m)", "wheel speeds from /joint_states",
                 "wheel speed (rad/s)", "battery from /battery", "voltage (V)"):
        assert any(word in label for label in labels), (word, labels)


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
