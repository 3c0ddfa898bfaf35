"""`make demo-ros2` and `make sim-ros2` as a newcomer runs them (the module behind both)."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys

from helpers import ROOT, wait_until
from mctrl_node.sim import harness


def test_demo_drives_through_the_ros2_node_and_ends_with_a_stop() -> None:
    out = subprocess.run([sys.executable, "-m", "mctrl_node.ros2.demo"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for phase in ("forward", "turn left on the spot", "reverse", "stop"):
        assert phase in text
    assert "--params-file" in text and "mctrl.ros2.yaml" in text
    assert "(stop)" in text and "NOT A STOP" not in text
    travelled = [int(v) for v in re.search(r"travelled LF (-?\d+) RF (-?\d+)", text).groups()]
    assert travelled[0] != 0 and travelled[1] != 0
    odom = [float(v) for v in re.search(r"odometry x (-?[\d.]+) m y (-?[\d.]+)", text).groups()]
    truth = [float(v) for v in re.search(r"true pose x (-?[\d.]+) m y (-?[\d.]+)", text).groups()]
    assert abs(odom[0] - truth[0]) < 0.05 and abs(odom[1] - truth[1]) < 0.05


def test_sim_holds_until_interrupted_and_stops_the_robot(tmp_path) -> None:
    log = str(tmp_path / "sim.log")
    proc = harness.spawn([sys.executable, "-m", "mctrl_node.ros2.demo", "--hold"],
                         dict(os.environ), log)
    read = lambda: open(log).read()  # noqa: E731
    try:
        assert wait_until(lambda: "sim: running until Ctrl-C" in read(), 90.0), read()
        assert "ROS_DOMAIN_ID=" + os.environ["ROS_DOMAIN_ID"] in read()
        assert proc.poll() is None
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        assert proc.wait(30) == 0
    assert "(stop)" in read()
