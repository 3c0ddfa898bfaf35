"""The ROS 1 regression bags (test/ros/bags) as rosbag2 bags, sqlite3 or mcap, written
with rosbags: each message converted field by field with dgvmsg's ros1_bridge rules
(VRPM -> vrpm, ...), as a bridge would, so both generations replay the same scenario."""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Dict, cast

import yaml
from rosbags.rosbag1 import Reader as Reader1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from helpers import ROOT

DGVMSG = Path(ROOT) / "dgvmsg"
BAGS1 = Path(ROOT) / "test" / "ros" / "bags"
STORAGES = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
MESSAGES = ("DriverNode", "DriverVelocity", "Encounter", "EncounterV")


def store(ros2: bool):
    """rosbags' typestore of one generation, with that generation's dgvmsg."""
    s = get_typestore(Stores.ROS2_JAZZY if ros2 else Stores.ROS1_NOETIC)
    folder = DGVMSG / "ros2" / "msg" if ros2 else DGVMSG / "msg"
    types: Dict[str, Any] = {}
    for name in MESSAGES:
        types.update(get_types_from_msg((folder / (name + ".msg")).read_text(),
                                        "dgvmsg/msg/" + name))
    s.register(types)
    return s


def bridge_rules() -> Dict[str, Dict[str, str]]:
    with open(DGVMSG / "mapping_rules.yaml", encoding="utf-8") as f:
        return {"dgvmsg/msg/" + r["ros1_message_name"]: r["fields_1_to_2"]
                for r in yaml.safe_load(f)}


class Converter:
    """ROS 1 message objects (rosbags' dataclasses) -> ROS 2 ones."""

    def __init__(self) -> None:
        self.s2 = store(True)
        self.rules = bridge_rules()

    def __call__(self, obj: Any) -> Any:
        if isinstance(obj, list):
            return [self(o) for o in obj]
        if not dataclasses.is_dataclass(obj):
            return obj
        kind = cast(Any, obj).__msgtype__   # a rosbags message class's type name
        rule = self.rules.get(kind, {})
        values = {rule.get(f.name, f.name): self(getattr(obj, f.name))
                  for f in dataclasses.fields(obj) if f.name != "__msgtype__"}
        if kind == "std_msgs/msg/Header":
            values.pop("seq")
        return self.s2.types[kind](**values)


def convert(bag1: str, out: Path, storage: str) -> Path:
    """``test/ros/bags/<bag1>`` as a rosbag2 folder ``out`` in ``storage``."""
    s1, conv = store(False), Converter()
    with Reader1(BAGS1 / bag1) as r, Writer2(out, version=9,
                                            storage_plugin=STORAGES[storage]) as w:
        conns = {c.id: w.add_connection(c.topic, c.msgtype, typestore=conv.s2)
                 for c in r.connections}
        for c, t, raw in r.messages():
            msg = conv(s1.deserialize_ros1(raw, c.msgtype))
            w.write(conns[c.id], t, conv.s2.serialize_cdr(msg, c.msgtype))
    return out
