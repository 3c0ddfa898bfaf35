"""Processes a test starts: a node (rosrun or ros2 run) and its log, whether it is up,
the demo run to its end or held, a process's memory."""
from __future__ import annotations

import os
import re
import signal
import sys
from typing import Optional

from helpers import ROOT, ROS2, wait_until
from mctrl_node.sim import emulator


class NodeProcess:
    """A node started by a test (rosrun or ros2 run): its log and a clean stop."""

    def __init__(self, proc, log: str) -> None:
        self.proc = proc
        self.log_path = log

    def log(self) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as f:
            return f.read()

    def stop(self, sig: int = signal.SIGINT):
        from mctrl_node.sim import harness
        return harness.stop_process(self.proc, sig, timeout=15.0)


def up(node, emu: emulator.Emulator, pub=None, timeout: float = 20.0) -> None:
    """Wait until the node writes to the port and logs that it runs (and, given a
    publisher, until the node's subscription has matched it)."""
    assert emu.wait_for(lambda: len(emu.received) > 0, timeout), node.log()
    assert wait_until(lambda: "keepalive" in node.log(), timeout), node.log()
    if pub is not None:
        # rospy counts the connection once our header is written: what we publish from
        # then on waits in the socket behind it until the node has read it, none is lost.
        # rclpy counts our writer's match only: ros2_helpers.reader_matched waits for both
        assert wait_until(lambda: subscribers(pub) > 0, timeout), node.log()


def subscribers(pub) -> int:
    """How many subscribers a publisher of either generation has."""
    return pub.get_subscription_count() if ROS2 else pub.get_num_connections()


def run_demo(module: str) -> str:
    """``python -m MODULE`` (make demo / demo-ros2) to its end; checks that it drove
    every phase of its script and ended on a stop frame, and returns what it printed."""
    import subprocess
    out = subprocess.run([sys.executable, "-m", module], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert all(phase in text for phase in ("forward", "turn left on the spot", "reverse",
                                           "stop")), text
    assert "(stop)" in text and "NOT A STOP" not in text
    travelled = [int(v) for v in re.search(r"travelled LF (-?\d+) RF (-?\d+)", text).groups()]
    assert travelled[0] != 0 and travelled[1] != 0
    return text


class HeldDemo:
    """``python -m MODULE --hold`` (make sim / sim-ros2) until it says it runs; leaving
    the ``with`` block sends SIGTERM and keeps the exit status in ``status``."""

    def __init__(self, module: str, log: str) -> None:
        self.module = module
        self.log_path = log
        self.status: Optional[int] = None

    def read(self) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as f:
            return f.read()

    def __enter__(self) -> "HeldDemo":
        from mctrl_node.sim import harness
        self.proc = harness.spawn([sys.executable, "-m", self.module, "--hold"],
                                  dict(os.environ), self.log_path)
        assert wait_until(lambda: "sim: running until Ctrl-C" in self.read(), 90.0), self.read()
        return self

    def __exit__(self, *exc: object) -> None:
        os.killpg(self.proc.pid, signal.SIGTERM)
        self.status = self.proc.wait(30)


def node_rss_kib(pid: int) -> int:
    with open("/proc/{}/status".format(pid)) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")
