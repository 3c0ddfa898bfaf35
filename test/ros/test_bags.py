"""Bag regression: recorded /CtrlCmd inputs and feedback streams replayed through the node.

The bags are written by test/ros/bags/make_bags.py (rosbags, from the dgvmsg definitions);
a failure prints a diff of what the node should have done against what it did.
"""
from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import List, Tuple

import pytest

pytest.importorskip("rosbags", reason="rosbags needs Python >= 3.10")
from rosbags.rosbag1 import Reader  # noqa: E402

from helpers import holds_for, wait_until  # noqa: E402
from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.sim import emulator  # noqa: E402
from processes import up  # noqa: E402
from ros_messages import diff, encounter_lines  # noqa: E402
from wire import inject_all, matched_both_ways  # noqa: E402

BAGS = Path(__file__).resolve().parent / "bags"
MD5 = {"/CtrlCmd": "97330beae4312907dc78de56d0603bd5",
       "/DriverEncounterS": "2da812357f3c8c503991e46840b0a125"}


def read_bag(path: Path) -> List[Tuple[str, bytes]]:
    with Reader(path) as r:
        for c in r.connections:
            if c.topic in MD5:
                assert c.digest == MD5[c.topic], (c.topic, c.digest)
        return [(c.topic, bytes(raw)) for c, _, raw in r.messages()]


def test_bags_match_their_generator(tmp_path) -> None:
    import importlib.util
    spec = importlib.util.spec_from_file_location("make_bags", BAGS / "make_bags.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.write_all(tmp_path)
    for name in mod.BAGS:
        assert (tmp_path / name).read_bytes() == (BAGS / name).read_bytes(), \
            "{} is stale: run test/ros/bags/make_bags.py".format(name)


@pytest.mark.parametrize("bag,dirs", [("ctrlcmd.bag", ("1", "1")),
                                      ("ctrlcmd_inverted.bag", ("-1", "1"))])
def test_ctrlcmd_bag_produces_its_wire_frames(rosclient, emu: emulator.Emulator, start_node,
                                              bag: str, dirs) -> None:
    from std_msgs.msg import String

    from dgvmsg.msg import DriverVelocity
    pub = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=10, tcp_nodelay=True)
    node = start_node(emu.path, "115200", *dirs, "_cmd_timeout:=0")
    up(node, emu, pub)
    items = read_bag(BAGS / bag)
    steps = [(items[i][1], items[i + 1][1]) for i in range(0, len(items), 2)]
    expected: List[str] = []
    actual: List[str] = []
    current = p.hexdump(p.stop_frame())
    for raw_cmd, raw_exp in steps:
        msg = DriverVelocity().deserialize(raw_cmd)
        want = String().deserialize(raw_exp).data
        want = current if want == "unchanged" else want
        label = " ".join("{}:{}".format(d.add, d.VRPM) for d in msg.driver)
        t0 = time.monotonic()
        pub.publish(msg)
        emu.wait_for(lambda: _last_hex(emu, t0) == want, 3.0)
        holds_for(lambda: _last_hex(emu, t0) == want, 0.15)   # nothing else may show up
        seen: List[str] = []
        for c in emu.commands_since(t0):
            h = _hex(c)
            if not seen or seen[-1] != h:
                seen.append(h)
        if seen and seen[0] == current and want != current:
            seen = seen[1:]              # keepalives sent before the command arrived
        expected.append("{:<28} -> {}".format(label, want))
        actual.append("{:<28} -> {}".format(label, " | ".join(seen) or "(nothing)"))
        current = want
    pub.unregister()
    assert actual == expected, "\n" + diff(expected, actual)


def _hex(c: p.Command) -> str:
    return p.hexdump(c.encode())


def _last_hex(emu: emulator.Emulator, t0: float) -> str:
    cmds = emu.commands_since(t0)
    return _hex(cmds[-1]) if cmds else ""


def test_feedback_bag_produces_its_messages(rosclient, emu: emulator.Emulator,
                                            start_node) -> None:
    from std_msgs.msg import String

    from dgvmsg.msg import EncounterV
    items = read_bag(BAGS / "feedback.bag")
    chunks = [bytes.fromhex(String().deserialize(raw).data)
              for topic, raw in items if topic == "/wire/feedback"]
    want = [EncounterV().deserialize(raw) for topic, raw in items if topic == "/DriverEncounterS"]
    got: List[EncounterV] = []
    lock = threading.Lock()

    def on_msg(m: EncounterV) -> None:
        with lock:
            got.append(m)

    emu.faults.silent = True
    sub = rosclient.Subscriber("/DriverEncounterS", EncounterV, on_msg, queue_size=100)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: sub.get_num_connections() > 0, 10.0)
        matched_both_ways(emu, lambda: len(got))
        with lock:
            got.clear()
        inject_all(emu, chunks, lambda: len(got), len(want))
    finally:
        sub.unregister()

    with lock:
        got_lines = encounter_lines(got, "DrivStatus")
    want_lines = encounter_lines(want, "DrivStatus")
    assert got_lines == want_lines, "\n" + diff(want_lines, got_lines)
