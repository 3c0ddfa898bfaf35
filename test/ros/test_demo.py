"""`make demo` and `make sim` as a newcomer runs them (the module behind both targets)."""
from __future__ import annotations

import os
import re
import socket
import subprocess

from processes import HeldDemo, run_demo


def master_port_closed(uri: str) -> bool:
    port = int(re.search(r":(\d+)/", uri).group(1))
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) != 0


def test_demo_drives_and_ends_with_a_stop(tmp_path) -> None:
    text = run_demo("mctrl_node.ros_io.demo")
    assert "\x1b[K" not in text                      # not a terminal: plain lines
    assert master_port_closed(re.search(r"roscore on (\S+)", text).group(1))


def test_sim_holds_until_interrupted_and_cleans_up(tmp_path) -> None:
    with HeldDemo("mctrl_node.ros_io.demo", str(tmp_path / "sim.log")) as sim:
        uri = re.search(r"ROS_MASTER_URI=(\S+)", sim.read()).group(1)
        env = dict(os.environ, ROS_MASTER_URI=uri)
        topics = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                                timeout=30).stdout.split()
        assert "/CtrlCmd" in topics and "/DriverEncounterS" in topics
        assert sim.proc.poll() is None
    assert sim.status == 0
    assert "(stop)" in sim.read()
    assert master_port_closed(uri)
