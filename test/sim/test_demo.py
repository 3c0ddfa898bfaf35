"""`make demo` and `make sim` as a newcomer runs them (the module behind both targets)."""
from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys

from helpers import ROOT, wait_until
from mctrl_node.sim import harness


def master_port_closed(uri: str) -> bool:
    port = int(re.search(r":(\d+)/", uri).group(1))
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) != 0


def test_demo_drives_and_ends_with_a_stop(tmp_path) -> None:
    out = subprocess.run([sys.executable, "-m", "mctrl_node.sim.demo"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for phase in ("forward", "turn left on the spot", "reverse", "stop"):
        assert phase in text
    assert "(stop)" in text and "NOT A STOP" not in text
    travelled = [int(v) for v in re.search(r"travelled LF (-?\d+) RF (-?\d+)", text).groups()]
    assert travelled[0] != 0 and travelled[1] != 0
    assert "\x1b[K" not in text                      # not a terminal: plain lines
    assert master_port_closed(re.search(r"roscore on (\S+)", text).group(1))


def test_sim_holds_until_interrupted_and_cleans_up(tmp_path) -> None:
    log = str(tmp_path / "sim.log")
    proc = harness.spawn([sys.executable, "-m", "mctrl_node.sim.demo", "--hold"],
                         dict(os.environ), log)
    read = lambda: open(log).read()  # noqa: E731
    try:
        assert wait_until(lambda: "sim: running until Ctrl-C" in read(), 90.0), read()
        uri = re.search(r"ROS_MASTER_URI=(\S+)", read()).group(1)
        env = dict(os.environ, ROS_MASTER_URI=uri)
        topics = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                                timeout=30).stdout.split()
        assert "/CtrlCmd" in topics and "/DriverEncounterS" in topics
        assert proc.poll() is None
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        assert proc.wait(30) == 0
    assert "(stop)" in read()
    assert master_port_closed(uri)
