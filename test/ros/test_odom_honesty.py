"""The odometry's covariance on ROS 1 against an emulated chassis whose floor adds random
errors, the node's two variances set to the floor's: over 40 random drives, each from
~reset_odometry, the mean NEES of x, y and yaw lies within the chi-square bounds of a
consistent estimator."""
from __future__ import annotations

import collections
import math
from typing import Deque

import pytest

from helpers import wait_until
from honesty import TRAVEL, TURN, Drives, bounds, floor
from mctrl_node.sim import emulator, harness
from processes import NodeProcess, up
from ros1_helpers import drive_for, yaw

RUNS = 40
SEED = 20261222


@pytest.fixture
def floor_node(rosclient, roscore, tmp_path, cmd_vel):
    from nav_msgs.msg import Odometry
    from std_srvs.srv import Empty
    emu = emulator.Emulator(truth=floor(SEED), link_path=str(tmp_path / "tty")).start()
    node = NodeProcess(harness.spawn(
        ["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200", "1", "1",
         "_odom_travel_variance:={}".format(TRAVEL), "_odom_turn_variance:={}".format(TURN)],
        roscore.env(), str(tmp_path / "node.log")), str(tmp_path / "node.log"))
    last: Deque = collections.deque(maxlen=2)
    sub = rosclient.Subscriber("/odom", Odometry, last.append, queue_size=10)
    try:
        up(node, emu, cmd_vel)
        assert wait_until(lambda: bool(last), 20.0), node.log()
        rosclient.wait_for_service("/MCtrlNode/reset_odometry", 20.0)
        reset = rosclient.ServiceProxy("/MCtrlNode/reset_odometry", Empty)

        def latest():
            m = last[-1]
            p = m.pose.pose
            return p.position.x, p.position.y, yaw(p.orientation), m.pose.covariance
        yield Drives(emu, reset, lambda v, w, d: drive_for(cmd_vel, v, w, d), latest)
    finally:
        sub.unregister()
        node.stop()
        emu.stop()


def test_the_published_covariance_is_consistent_with_the_errors(floor_node) -> None:
    for k in range(RUNS):
        value = floor_node.run(SEED + k, 1.5)
        assert math.isfinite(value)
    lo, hi = bounds(RUNS)
    assert lo <= floor_node.mean() <= hi, (floor_node.mean(), lo, hi, floor_node.values)
