"""mctrl-tour on ROS 2 (view.launch.xml's driver): it drives the node over cmd_vel and
ends on Ctrl-C."""
from __future__ import annotations

import os
import signal

from helpers import wait_until
from mctrl_node.sim import harness, tour
from processes import NodeProcess, up


def test_the_tour_drives_the_chassis_and_stops_on_ctrl_c(emu, start_node2, tmp_path) -> None:
    node = start_node2(emu.path, "115200", "1", "1")
    up(node, emu)
    log = str(tmp_path / "tour.log")
    driver = NodeProcess(harness.spawn(["mctrl-tour"], dict(os.environ), log), log)
    try:
        # the first side of the square: both sides forward at the tour's speed
        assert emu.wait_for(lambda: min(emu.firmware.rpm) > 100, 20.0), driver.log()
        assert wait_until(lambda: emu.firmware.pose.x > tour.SIDE / 4, 10.0)
        assert abs(emu.firmware.pose.y) < 0.05
    finally:
        status = driver.stop(signal.SIGINT)
    assert status == 0, driver.log()
    assert "Traceback" not in driver.log()
