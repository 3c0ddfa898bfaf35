"""The odometry's covariance on ROS 2 against an emulated chassis whose floor adds random
errors, the node's two variances set to the floor's: over 40 random drives, each from
~/reset_odometry, the mean NEES of x, y and yaw lies within the chi-square bounds of a
consistent estimator."""
from __future__ import annotations

import collections
import math
import time
from typing import Deque

from helpers import wait_until
from honesty import TRAVEL, TURN, Drives, bounds, floor
from mctrl_node.sim import emulator
from processes import up
from ros2_helpers import call, send_twist, twist_publisher

RUNS = 40
SEED = 20261223


def test_the_published_covariance_is_consistent_with_the_errors(rcl, participant, tmp_path,
                                                                 start_node2) -> None:
    from nav_msgs.msg import Odometry
    from std_srvs.srv import Empty
    emu = emulator.Emulator(truth=floor(SEED), link_path=str(tmp_path / "tty")).start()
    last: Deque = collections.deque(maxlen=2)
    sub = rcl.node.create_subscription(
        Odometry, "/odom", lambda m: last.append(m), 10)
    try:
        vel = twist_publisher(participant, stamped=False)
        node = start_node2(emu.path, "--ros-args", "-p", "enable_stamped_cmd_vel:=false",
                           "-p", "odom_travel_variance:={}".format(TRAVEL),
                           "-p", "odom_turn_variance:={}".format(TURN))
        up(node, emu, vel)
        assert wait_until(lambda: bool(last), 20.0), node.log()

        def command(v: float, w: float, seconds: float) -> None:
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                send_twist(participant, vel, v, w)
                time.sleep(0.05)     # pacing: a commander at 20 Hz

        def latest():
            m = last[-1]
            p = m.pose.pose
            th = 2.0 * math.atan2(p.orientation.z, p.orientation.w)
            return p.position.x, p.position.y, th, list(m.pose.covariance)
        drives = Drives(emu, lambda: call(rcl, Empty, "/MCtrlNode/reset_odometry",
                                          Empty.Request()), command, latest)
        for k in range(RUNS):
            assert math.isfinite(drives.run(SEED + k, 1.5))
        lo, hi = bounds(RUNS)
        assert lo <= drives.mean() <= hi, (drives.mean(), lo, hi, drives.values)
    finally:
        rcl.node.destroy_subscription(sub)
        emu.stop()
