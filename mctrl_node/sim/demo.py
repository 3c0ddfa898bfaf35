"""The demo's run, the same on both generations: the node driving an emulated
controller, no hardware, while a live table shows what it does.

A generation's side (``ros_io.demo.Ros1``: a private roscore and rosrun; ``ros2_io.demo.Ros2``)
starts ROS and the node's command line; ``run`` starts the emulator and the node,
drives a short script over ``/CtrlCmd``, compares odometry with the emulator's true
pose, and stops the node (the last frame on the wire is a stop). ``--hold`` leaves
everything running until Ctrl-C.
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any, Callable, List, Optional, TextIO, Tuple

from ..core import protocol
from ..core.kinematics import wrap
from . import emulator, harness

#: (seconds, left RPM, right RPM, what)
SCRIPT: List[Tuple[float, int, int, str]] = [
    (2.5, 600, 600, "forward"),
    (1.8, -300, 300, "turn left on the spot"),
    (2.5, -600, -600, "reverse"),
    (1.5, 0, 0, "stop"),
]


class Table:
    """The live table: refreshes in place on a terminal, plain lines otherwise."""

    HEADER = "{:<22} {:>6} {:>6} {:>11} {:>11} {:>11} {:>11} {:>6} {:>7} {:>7} {:>6}".format(
        "phase", "cmd L", "cmd R", "enc LF", "enc RF", "enc LB", "enc RB", "fb/s",
        "odom x", "odom y", "yaw")

    def __init__(self, stream: TextIO = sys.stdout) -> None:
        self.stream = stream
        self.tty = stream.isatty()
        self._printed_header = False
        self._rows = 0

    def row(self, phase: str, left: int, right: int, mon: "Monitor") -> None:
        x, y, yaw = mon.pose
        line = ("{:<22} {:>6} {:>6} {:>11} {:>11} {:>11} {:>11} {:>6.1f} {:>7.3f} {:>7.3f} "
                "{:>5.0f}d").format(phase[:22], left, right, *mon.encoders, mon.rate(), x, y,
                                     math.degrees(yaw))
        if not self._printed_header:
            print(self.HEADER, file=self.stream)
            self._printed_header = True
        self._rows += 1
        if self.tty:
            self.stream.write("\r\x1b[K" + line)
        elif self._rows % 5 == 1:  # a log file gets two lines a second, not ten
            self.stream.write(line + "\n")
        self.stream.flush()

    def end(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


class Monitor:
    """The latest counts, pose and frame rate, from DriverEncounterS and odom messages
    (``on_encounters``, ``on_odom``: the fields are the same on ROS 1 and ROS 2)."""

    def __init__(self) -> None:
        self.encoders: Tuple[int, ...] = (0, 0, 0, 0)
        self.pose: Tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._times: List[float] = []
        self._lock = threading.Lock()
        self.messages = 0

    def on_odom(self, msg: Any) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        self.pose = (p.x, p.y, 2.0 * math.atan2(q.z, q.w))

    def on_encounters(self, msg: Any) -> None:
        now = time.monotonic()
        with self._lock:
            self.encoders = tuple(e.encounter for e in msg.cnt)
            self._times.append(now)
            self._times = [t for t in self._times if now - t <= 1.0]
            self.messages += 1

    def rate(self) -> float:
        now = time.monotonic()
        with self._lock:
            return float(len([t for t in self._times if now - t <= 1.0]))


#: The clone this module runs from, when it runs from one (not from an install space).
SOURCE_TREE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _interrupt(signum: int, _frame: object) -> None:
    raise KeyboardInterrupt


def run(hold: bool, side_of: Callable[[str], Any]) -> int:
    """The demo on one ROS generation (``side_of(workdir)``: ros_io.demo's or ros2_io.demo's)."""
    # Ctrl-C, SIGTERM and a closed terminal all end in the same clean-up below, even when
    # a non-interactive shell started us with SIGINT ignored.
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _interrupt)
    workdir = tempfile.mkdtemp(prefix="mctrl-demo-")
    side = side_of(workdir)
    emu: Optional[emulator.Emulator] = None
    node = None
    status = 1
    try:
        side.start()
        emu = emulator.Emulator(link_path=os.path.join(workdir, "ttyMCTRL")).start()
        node_cmd = side.node_command(emu.path)
        print("{}: emulated controller on {} -> {}".format(side.name, emu.path, emu.slave_name))
        print("{}: {}".format(side.name, " ".join(node_cmd)), flush=True)
        node = harness.spawn(node_cmd, side.env(), os.path.join(workdir, "node.log"))
        drive(emu, node, workdir, side)
        if hold:
            hold_until_interrupt(side, emu, Table(), side.monitor)
        status = 0
    except KeyboardInterrupt:
        status = 0 if hold else 130
    except RuntimeError as err:
        print("{}: {}".format(side.name, err), file=sys.stderr)
    finally:
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, signal.SIG_IGN)   # a second Ctrl-C must not cut the clean-up
        if node is not None:
            harness.stop_process(node, signal.SIGINT)
        last = emu.last_command() if emu is not None else None
        if last is not None:
            print("{}: node stopped; last frame on the wire: {} ({})".format(
                side.name, protocol.hexdump(last.encode()),
                "stop" if last.is_stop else "NOT A STOP"))
            if not last.is_stop:
                status = 1
        if emu is not None:
            emu.stop()
        side.stop()
    return status


def drive(emu: emulator.Emulator, node: "subprocess.Popen[bytes]", workdir: str,
          side: Any) -> None:
    """The scripted drive over CtrlCmd with the live table, then the summary."""
    mon = side.monitor = side.client()
    if not emu.wait_for(lambda: bool(emu.received), 20.0):
        raise RuntimeError("the node sent nothing to the controller; see " + workdir)
    end = time.monotonic() + 10.0
    while not side.connected() or mon.messages == 0:
        if time.monotonic() > end or node.poll() is not None:
            raise RuntimeError("the node did not come up; see {}/node.log".format(workdir))
        time.sleep(0.05)
    table = Table()
    for seconds, left, right, phase in SCRIPT:
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            side.send(left, right)   # 10 Hz, like `rostopic pub -r 10`
            table.row(phase, left, right, mon)
            time.sleep(0.1)
    table.end()
    print("{}: wheels travelled LF {} RF {} LB {} RB {} mm; {} control frames received, "
          "{} feedback frames sent".format(
              side.name, *(protocol.encoder_delta(e, 0) for e in emu.firmware.encoders),
              len(emu.received), emu.frames_sent))
    x, y, yaw = mon.pose
    truth = emu.firmware.pose
    print("{}: odometry x {:.3f} m y {:.3f} m yaw {:.1f} deg; the emulator's true pose "
          "x {:.3f} m y {:.3f} m yaw {:.1f} deg".format(
              side.name, x, y, math.degrees(yaw), truth.x, truth.y,
              math.degrees(wrap(truth.theta))))


def hold_until_interrupt(side: Any, emu: emulator.Emulator, table: Table, mon: Any) -> None:
    print("\nsim: running until Ctrl-C. In another shell:\n" + side.hold_hint(), flush=True)
    while True:
        cmd = emu.firmware.command
        table.row("sim (Ctrl-C ends)", cmd.left_rpm if cmd else 0, cmd.right_rpm if cmd else 0,
                  mon)
        time.sleep(0.25)


def main(argv: Optional[List[str]], side_of: Callable[[str], Any], doc: str,
         target: str) -> int:
    """A generation's demo command: ``--hold`` keeps it running (make ``target``)."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--hold", action="store_true",
                   help="keep running until Ctrl-C (make {})".format(target))
    return run(p.parse_args(argv).hold, side_of)
