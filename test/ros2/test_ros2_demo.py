"""`make demo-ros2` and `make sim-ros2` as a newcomer runs them (the module behind both)."""
from __future__ import annotations

import os
import re

from processes import HeldDemo, run_demo


def test_demo_drives_through_the_ros2_node_and_ends_with_a_stop() -> None:
    text = run_demo("mctrl_node.ros2_io.demo")
    assert "--params-file" in text and "mctrl.ros2.yaml" in text
    odom = [float(v) for v in re.search(r"odometry x (-?[\d.]+) m y (-?[\d.]+)", text).groups()]
    truth = [float(v) for v in re.search(r"true pose x (-?[\d.]+) m y (-?[\d.]+)", text).groups()]
    assert abs(odom[0] - truth[0]) < 0.05 and abs(odom[1] - truth[1]) < 0.05


def test_sim_holds_until_interrupted_and_stops_the_robot(tmp_path) -> None:
    with HeldDemo("mctrl_node.ros2_io.demo", str(tmp_path / "sim.log")) as sim:
        assert "ROS_DOMAIN_ID=" + os.environ["ROS_DOMAIN_ID"] in sim.read()
        assert sim.proc.poll() is None
    assert sim.status == 0 and "(stop)" in sim.read()
