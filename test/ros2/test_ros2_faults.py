"""Fault injection against the ROS 2 node: the README's safety table, on rclpy."""
from __future__ import annotations

import math
import threading
import time
from typing import List, Tuple

from helpers import send_until, wait_until
from mctrl_node.core import protocol as p
from processes import node_rss_kib, up
from ros2_helpers import Diag, Recorder, command_publisher, drive_until
from ros_messages import cmd
from wire import matched_both_ways, seeded_stream, sides_since, unplug_while_driving

STREAM, STREAM_FRAMES = seeded_stream(frames=300, size=512 * 1024)


def test_garbage_and_chunks_give_exactly_the_embedded_frames(rcl, emu, start_node2) -> None:
    from dgvmsg.msg import EncounterV
    got: List[Tuple[int, ...]] = []
    lock = threading.Lock()

    def on_msg(m) -> None:
        with lock:
            got.append(tuple(e.encounter for e in m.cnt) + tuple(e.driv_status for e in m.cnt))
    emu.faults.silent = True
    from rclpy.qos import QoSProfile

    from mctrl_node.ros2 import qos
    sub = rcl.node.create_subscription(EncounterV, "/DriverEncounterS", on_msg,
                                       QoSProfile(depth=5000, reliability=qos.STATE.reliability))
    diag = Diag(rcl)
    try:
        node = start_node2(emu.path, "115200", "1", "1")
        up(node, emu)
        probes = matched_both_ways(emu, lambda: len(got))
        with lock:
            got.clear()
        for i in range(0, len(STREAM), 997):        # odd chunks
            emu.inject(STREAM[i:i + 997])
            time.sleep(0.002)   # pacing: ~500 kB/s, a burst at a time
        assert wait_until(lambda: len(got) >= len(STREAM_FRAMES), 30.0), len(got)
        want = [fb.encoders + tuple(int(b) for b in fb.driver_lost) for fb in STREAM_FRAMES]
        with lock:
            assert got == want
        ref = p.FeedbackParser()
        ref.feed(STREAM)
        assert wait_until(lambda: diag.value("serial link", "feedback frames")
                          == str(len(STREAM_FRAMES) + probes), 5.0)
        assert diag.value("serial link", "checksum errors") == str(ref.stats.checksum_errors)
        assert diag.value("serial link", "resyncs") == str(ref.stats.resyncs)
    finally:
        rcl.node.destroy_subscription(sub)
        diag.rec.close()


def test_silent_controller_unplug_and_diagnostic_levels(rcl, emu, start_node2) -> None:
    diag = Diag(rcl)
    try:
        node = start_node2(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: diag.level("serial link") == 0, 5.0)
        # the link's OK goes out at once, maybe before the first feedback frame: the
        # statuses that need one follow with the next array
        others = ("motor drivers", "BMS and sensors", "battery", "RC override", "bumpers",
                  "commands")
        assert wait_until(lambda: [diag.level(n) for n in others] == [0] * 6, 5.0), \
            [diag.level(n) for n in others]
        assert diag.status("serial link").hardware_id.endswith(emu.path)
        emu.faults.silent = True
        t0 = time.monotonic()
        assert wait_until(lambda: diag.level("serial link") == 2, 3.0)
        assert time.monotonic() - t0 < 1.0
        assert "silent" in diag.status("serial link").message
        emu.faults.silent = False
        assert wait_until(lambda: diag.level("serial link") == 0, 3.0)
        emu.unplug()
        assert wait_until(lambda: diag.level("serial link") == 2 and
                          "not open" in diag.status("serial link").message, 3.0)
        emu.replug()
        assert wait_until(lambda: diag.level("serial link") == 0, 5.0)
    finally:
        diag.rec.close()


def test_unplug_during_motion_a_stale_command_never_restarts(rcl, emu, start_node2) -> None:
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu, pub)
    unplug_while_driving(emu, lambda: cmd(pub, (100, 600), (101, 600)))
    drive_until(emu, pub, 300)
    assert node.proc.poll() is None and "Traceback" not in node.log()
    log = node.log()
    assert log.count(" lost (") == 1 and "open again" in log, log     # said once each


def test_command_flood_and_a_busy_executor_leave_the_keepalive_alone(rcl, emu,
                                                                     start_node2) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args", "-p", "cmd_timeout:=0.0")
    up(node, emu, pub)
    rss0 = node_rss_kib(node.proc.pid)
    big = DriverVelocity(driver=[DriverNode(add=100 + (k % 2), vrpm=k % 3000)
                                 for k in range(10000)])
    big.driver[-2].vrpm, big.driver[-1].vrpm = 777, 888
    t0 = time.monotonic()
    end = t0 + 4.0
    i = 0
    while time.monotonic() < end:       # small commands, and big ones the executor chews on
        cmd(pub, (100, i % 3000), (101, i % 3000))
        if i % 10 == 0:
            pub.publish(big)
        i += 1
        time.sleep(0.001)   # pacing: a flooding commander, ~1000 messages/s
    pub.publish(big)
    assert emu.wait_for(lambda: sides_since(emu, t0)[-1] == (777, 888), 5.0)  # latest wins
    times = [r.time for r in emu.received_since(t0)]
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert max(gaps) < 0.2, max(gaps)       # the keepalive thread, whatever the executor does
    assert node_rss_kib(node.proc.pid) - rss0 < 20 * 1024
    assert node.proc.poll() is None


def test_a_subscriber_that_stops_reading_stalls_nothing(rcl, emu, start_node2) -> None:
    import rclpy
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    stalled_ctx = rclpy.Context()
    rclpy.init(context=stalled_ctx)
    stalled = rclpy.create_node("stalled_reader", context=stalled_ctx)
    stalled.create_subscription(Odometry, "/odom", lambda m: None, 10)  # never spun
    live = Recorder(rcl, EncounterV, "/DriverEncounterS")
    try:
        node = start_node2(emu.path, "115200", "1", "1")
        up(node, emu)
        live.wait(5, 15.0)
        n = len(live.snapshot())
        live.wait(n + 40, 10.0)                        # ~20 frames/s keep flowing
        assert node.proc.poll() is None
    finally:
        live.close()
        stalled.destroy_node()
        stalled_ctx.shutdown()


def test_non_finite_cmd_vel_is_rejected(rcl, emu, start_node2) -> None:
    from geometry_msgs.msg import Twist

    from mctrl_node.ros2 import qos
    vel = rcl.node.create_publisher(Twist, "/cmd_vel", qos.COMMAND)
    node = start_node2(emu.path, "115200", "1", "1", "--ros-args",
                       "-p", "enable_stamped_cmd_vel:=false")    # Kilted's default is true
    up(node, emu, vel)
    good = Twist()
    good.linear.x = 0.3
    t0 = time.monotonic()
    assert send_until(lambda: vel.publish(good),
                      lambda: any(left > 0 for left, _ in sides_since(emu, t0)))
    bad = Twist()
    bad.linear.x = math.nan
    bad.angular.z = math.inf
    t1 = time.monotonic()
    for _ in range(5):
        vel.publish(bad)
        time.sleep(0.05)   # pacing: five bad commands from a commander at 20 Hz
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)   # the timeout, not NaN
    assert wait_until(lambda: "non-finite" in node.log(), 3.0)
    assert all(abs(left) <= 3500 for left, _ in sides_since(emu, t1))
