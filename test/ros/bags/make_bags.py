#!/usr/bin/env python3
"""Regenerate the regression bags of test/ros/bags/ with rosbags, from the dgvmsg definitions.

    bash dev/rosenv .venv/bin/python test/ros/bags/make_bags.py

- ``ctrlcmd.bag``: ``/CtrlCmd`` (dgvmsg/DriverVelocity) inputs, each followed on
  ``/expected/wire`` (std_msgs/String, hex) by the control frame the node must send for it
  (started ``MCtrlNode <tty> 115200 1 1 _cmd_timeout:=0``), or by ``unchanged``.
- ``ctrlcmd_inverted.bag``: the same inputs for ``MCtrlNode <tty> 115200 -1 1``.
- ``feedback.bag``: ``/wire/feedback`` (std_msgs/String, hex) chunks to write on the line
  (garbage, split, merged and broken frames included), and on ``/DriverEncounterS``
  (dgvmsg/EncounterV) the messages the node must publish for them, stamps zero.

The expected values are written from the scenario's own numbers, not by running the node.
Needs rosbags (Python >= 3.10, in the test venv); the node never imports it.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import List, Optional, Tuple

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2]))

from rosbags.rosbag1 import Writer  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

from mctrl_node.core import protocol  # noqa: E402

MSG_DIR = HERE.parents[2] / "dgvmsg" / "msg"
MESSAGES = ("DriverNode", "DriverVelocity", "Encounter", "EncounterV")

#: (description, [(add, VRPM)], expected (left, right) on the wire for dirs 1 1, or None
#: when the frame must not change)
COMMANDS: List[Tuple[str, List[Tuple[int, int]], Optional[Tuple[int, int]]]] = [
    ("forward 100 (manual 5.3.4)", [(100, 100), (101, 100)], (100, 100)),
    ("stop (manual 5.3.4)", [(100, 0), (101, 0)], (0, 0)),
    ("turn", [(100, 300), (101, -300)], (300, -300)),
    ("right side only", [(101, 120)], (300, 120)),
    ("left side only", [(100, -80)], (-80, 120)),
    ("unknown address ignored", [(102, 999)], None),
    ("over the limit, clamped", [(100, 4000), (101, -2 ** 31)], (3500, -3500)),
    ("last entry for a side wins", [(100, 1), (100, 2), (101, 3)], (2, 3)),
    ("reverse", [(101, -1500), (100, -1500)], (-1500, -1500)),
    ("stop again", [(100, 0), (101, 0)], (0, 0)),
]


def typestore():
    store = get_typestore(Stores.ROS1_NOETIC)
    types = {}
    for name in MESSAGES:
        text = (MSG_DIR / (name + ".msg")).read_text()
        types.update(get_types_from_msg(text, "dgvmsg/msg/" + name))
    store.register(types)
    return store


def wire(left: int, right: int) -> str:
    return protocol.hexdump(protocol.encode_command(left, right))


def write_ctrl(path: Path, store, left_dir: int) -> None:
    DriverNode = store.types["dgvmsg/msg/DriverNode"]
    DriverVelocity = store.types["dgvmsg/msg/DriverVelocity"]
    String = store.types["std_msgs/msg/String"]
    if path.exists():
        path.unlink()
    with Writer(path) as w:
        c_cmd = w.add_connection("/CtrlCmd", "dgvmsg/msg/DriverVelocity", typestore=store)
        c_exp = w.add_connection("/expected/wire", "std_msgs/msg/String", typestore=store)
        t = 1_000_000_000
        for _what, entries, expect in COMMANDS:
            msg = DriverVelocity(driver=[DriverNode(name="", add=a, VRPM=v, Vspeed=0.0)
                                         for a, v in entries])
            w.write(c_cmd, t, store.serialize_ros1(msg, "dgvmsg/msg/DriverVelocity"))
            text = "unchanged" if expect is None else wire(expect[0] * left_dir, expect[1])
            w.write(c_exp, t + 1, store.serialize_ros1(String(data=text),
                                                       "std_msgs/msg/String"))
            t += 100_000_000


def feedback_scenario() -> Tuple[List[bytes], List[List[Tuple[int, int, int]]]]:
    """Chunks for the line and, per message the node must publish, (devadd, count, status)."""
    chunks: List[bytes] = []
    expected: List[List[Tuple[int, int, int]]] = []

    def frame(enc, comm1: int = 0, length: int = protocol.FEEDBACK_LENGTH_DEFAULT) -> bytes:
        return protocol.encode_feedback(protocol.make_feedback(enc, comm1=comm1,
                                                               length_byte=length))

    def expect(enc, comm1: int = 0) -> None:
        expected.append([(100 + i, e % 2 ** 32, (comm1 >> i) & 1) for i, e in enumerate(enc)])

    e1 = (0, 0, 0, 0)
    chunks.append(frame(e1))
    expect(e1)
    e2 = (100, 101, 102, 103)
    f2 = frame(e2)
    chunks += [f2[:10], f2[10:51], f2[51:]]                      # split in three reads
    expect(e2)
    e3, e4 = (200, 4294967295, 200, 4294967290), (300, 5, 301, 6)  # wrap
    chunks.append(frame(e3, comm1=0b0101) + frame(e4, length=0x31))  # merged, both lengths
    expect(e3, 0b0101)
    expect(e4)
    bad = bytearray(frame((9, 9, 9, 9)))
    bad[-1] ^= 0xFF
    chunks.append(b"\x00\xff garbage \x88" + bytes(bad))         # garbage and a bad checksum
    e5 = (400, 10, 401, 11)
    chunks.append(frame((7, 7, 7, 7))[:25] + frame(e5, comm1=0b1111))  # truncated, then good
    expect(e5, 0b1111)
    odd = bytearray(frame((8, 8, 8, 8)))
    odd[2] = 0x30
    odd[-1] = protocol.checksum(odd[:-1])
    chunks.append(bytes(odd))                                   # unknown length byte
    e6 = (500, 20, 501, 21)
    chunks.append(frame(e6))
    expect(e6)
    return chunks, expected


def write_feedback(path: Path, store) -> None:
    String = store.types["std_msgs/msg/String"]
    Encounter = store.types["dgvmsg/msg/Encounter"]
    EncounterV = store.types["dgvmsg/msg/EncounterV"]
    Header = store.types["std_msgs/msg/Header"]
    Time = store.types["builtin_interfaces/msg/Time"]
    chunks, expected = feedback_scenario()
    if path.exists():
        path.unlink()
    zero = Time(sec=0, nanosec=0)
    with Writer(path) as w:
        c_wire = w.add_connection("/wire/feedback", "std_msgs/msg/String", typestore=store)
        c_out = w.add_connection("/DriverEncounterS", "dgvmsg/msg/EncounterV", typestore=store)
        t = 1_000_000_000
        for chunk in chunks:
            w.write(c_wire, t, store.serialize_ros1(String(data=chunk.hex()),
                                                    "std_msgs/msg/String"))
            t += 10_000_000
        for entries in expected:
            msg = EncounterV(cnt=[Encounter(header=Header(seq=0, stamp=zero, frame_id="base_link"),
                                            devadd=a, now=zero, encounter=c, DrivStatus=s)
                                  for a, c, s in entries])
            w.write(c_out, t, store.serialize_ros1(msg, "dgvmsg/msg/EncounterV"))
            t += 10_000_000


BAGS = ("ctrlcmd.bag", "ctrlcmd_inverted.bag", "feedback.bag")


def write_all(out: Path) -> None:
    store = typestore()
    write_ctrl(out / "ctrlcmd.bag", store, left_dir=1)
    write_ctrl(out / "ctrlcmd_inverted.bag", store, left_dir=-1)
    write_feedback(out / "feedback.bag", store)


def main(argv: Optional[List[str]] = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    out = Path(args[1]) if len(args) == 2 and args[0] == "--out" else HERE
    write_all(out)
    for name in BAGS:
        print("wrote", os.path.relpath(str(out / name)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
