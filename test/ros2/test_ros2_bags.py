"""Bag regression on ROS 2: the regression bags as rosbag2 (sqlite3 and mcap, written and
read by rosbags) replayed through the node, and a run recorded to rosbag2 and plotted."""
from __future__ import annotations

import subprocess
import threading
import time
from pathlib import Path
from typing import List, Tuple

import pytest

from bags2 import STORAGES, convert, store  # noqa: E402  (after helpers: sys.path)
from helpers import ROOT, holds_for, send_until
from mctrl_node.core import protocol as p
from processes import up
from ros2_helpers import Recorder, command_publisher, drive_until
from ros_messages import cmd, diff, encounter_lines
from wire import inject_all, matched_both_ways


def read2(path: Path) -> List[Tuple[str, bytes]]:
    from rosbags.highlevel import AnyReader
    with AnyReader([path], default_typestore=store(True)) as r:
        return [(c.topic, bytes(raw)) for c, _, raw in r.messages()]


@pytest.mark.parametrize("storage", sorted(STORAGES))
@pytest.mark.parametrize("bag,dirs", [("ctrlcmd.bag", ("1", "1")),
                                      ("ctrlcmd_inverted.bag", ("-1", "1"))])
def test_ctrlcmd_bag_produces_its_wire_frames(rcl, emu, start_node2, tmp_path, storage, bag,
                                              dirs) -> None:
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String
    items = read2(convert(bag, tmp_path / "in", storage))
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", *dirs, "--ros-args", "-p", "cmd_timeout:=0.0")
    up(node, emu, pub)
    expected: List[str] = []
    actual: List[str] = []
    current = p.hexdump(p.stop_frame())
    for (_, raw_cmd), (_, raw_exp) in zip(items[0::2], items[1::2]):
        want = deserialize_message(raw_exp, String).data
        want = current if want == "unchanged" else want
        t0 = time.monotonic()
        pub.publish(raw_cmd)                 # the bag's CDR bytes as they are
        emu.wait_for(lambda: _last(emu, t0) == want, 3.0)
        holds_for(lambda: _last(emu, t0) == want, 0.15)   # nothing else may show up
        seen: List[str] = []
        for c in emu.commands_since(t0):
            h = p.hexdump(c.encode())
            if not seen or seen[-1] != h:
                seen.append(h)
        if seen and seen[0] == current and want != current:
            seen = seen[1:]
        expected.append(want)
        actual.append(" | ".join(seen) or "(nothing)")
        current = want
    rcl.node.destroy_publisher(pub)
    assert actual == expected, "\n" + diff(expected, actual)


def _last(emu, t0: float) -> str:
    cmds = emu.commands_since(t0)
    return p.hexdump(cmds[-1].encode()) if cmds else ""


@pytest.mark.parametrize("storage", sorted(STORAGES))
def test_feedback_bag_produces_its_messages(rcl, emu, start_node2, tmp_path, storage) -> None:
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String

    from dgvmsg.msg import EncounterV
    items = read2(convert("feedback.bag", tmp_path / "in", storage))
    chunks = [bytes.fromhex(deserialize_message(raw, String).data)
              for topic, raw in items if topic == "/wire/feedback"]
    want = [deserialize_message(raw, EncounterV) for topic, raw in items
            if topic == "/DriverEncounterS"]
    emu.faults.silent = True
    rec = Recorder(rcl, EncounterV, "/DriverEncounterS", 100)
    node = start_node2(emu.path, "115200", "1", "1")
    try:
        up(node, emu)
        matched_both_ways(emu, lambda: len(rec.snapshot()))
        rec.clear()
        inject_all(emu, chunks, lambda: len(rec.snapshot()), len(want))
    finally:
        rec.close()
    got_lines = encounter_lines(rec.snapshot(), "driv_status")
    want_lines = encounter_lines(want, "driv_status")
    assert got_lines == want_lines, "\n" + diff(want_lines, got_lines)


class BagRecorder:
    """What `ros2 bag record` does for a few topics: the CDR bytes into rosbag2 (written
    on this thread at the end: sqlite3 objects stay on the thread that made them)."""

    def __init__(self, rcl, path: Path, storage: str, topics) -> None:
        from rosbags.rosbag2 import Writer
        self._lock = threading.Lock()
        self._got: List[Tuple[object, int, bytes]] = []
        self.writer = Writer(path, version=9, storage_plugin=STORAGES[storage])
        self.writer.open()
        ts = store(True)
        self._subs = []
        for topic, cls, msgtype in topics:
            conn = self.writer.add_connection(topic, msgtype, typestore=ts)
            self._subs.append(rcl.node.create_subscription(
                cls, topic, lambda raw, c=conn: self._write(c, raw), 50, raw=True))
        self._rcl = rcl

    def _write(self, conn, raw: bytes) -> None:
        with self._lock:
            self._got.append((conn, time.time_ns(), raw))

    @property
    def count(self) -> int:
        return len(self._got)

    def close(self) -> None:
        for s in self._subs:
            self._rcl.node.destroy_subscription(s)
        with self._lock:
            for conn, t, raw in self._got:
                self.writer.write(conn, t, raw)
            self.writer.close()


@pytest.mark.parametrize("storage", sorted(STORAGES))
def test_a_recorded_ros2_bag_reads_back_and_plots(rcl, emu, start_node2, tmp_path,
                                                  storage) -> None:
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import BatteryState, JointState
    topics = [("/odom", Odometry, "nav_msgs/msg/Odometry"),
              ("/joint_states", JointState, "sensor_msgs/msg/JointState"),
              ("/battery", BatteryState, "sensor_msgs/msg/BatteryState")]
    bag = tmp_path / "run"
    rec = BagRecorder(rcl, bag, storage, topics)
    pub = command_publisher(rcl)
    node = start_node2(emu.path, "115200", "1", "1")
    try:
        up(node, emu, pub)
        drive_until(emu, pub, 800)
        driving = time.monotonic()
        # driving while the recorder records: 30 messages, and 1.5 s of it (a busy
        # machine may hand the recorder its first 30 in a burst, before the robot moved)
        assert send_until(lambda: cmd(pub, (100, 800), (101, 800)),
                          lambda: rec.count > 30 and time.monotonic() - driving > 1.5,
                          10.0, period=0.1)
    finally:
        rec.close()
    from rosbags.highlevel import AnyReader
    with AnyReader([bag], default_typestore=store(True)) as r:
        odom = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages()
                if c.topic == "/odom"]
    assert odom and odom[-1].pose.pose.position.x > 0.05
    png = tmp_path / "run.png"
    out = subprocess.run(["mctrl-tool", "plot", str(bag), "-o", str(png)], capture_output=True,
                         text=True, timeout=120, cwd=ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
    assert png.stat().st_size > 10000
