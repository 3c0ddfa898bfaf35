"""Templates of the per-frame messages give what the generation's own serializer gives
for the same numbers (random ones, many times): byte for byte on ROS 1; on ROS 2 the
same message read back (Fast CDR leaves its alignment padding uninitialized, so those
bytes differ from one serialization to the next)."""
from __future__ import annotations

import random
import struct
from typing import Any, Callable, Dict, List, Tuple

import pytest

from helpers import ROS2
from mctrl_node.common import messages, packed
from mctrl_node.core.odometry import OdomState
from mctrl_node.core.settings import make_settings

RUNS = 200


def types() -> Any:
    if ROS2:
        from mctrl_node.ros2.state import TYPES
    else:
        from mctrl_node.ros.state import TYPES
    return TYPES


def value(code: str, rng: random.Random) -> Any:
    if code == "d":
        return rng.choice([rng.uniform(-1e3, 1e3), 0.0, -0.0, 1e-300, float("inf")])
    bits = 8 * struct.calcsize(code)
    if code.islower():
        low, high = -(1 << (bits - 1)), (1 << (bits - 1)) - 1
    else:
        low, high = 0, (1 << bits) - 1
    return rng.choice([low, high, 0, rng.randint(low, high)])


def kinds() -> List[Tuple[str, Callable[[], Any], List[Tuple[str, str, str]]]]:
    t = types()
    s = make_settings({"frame_id": "r2/base_link", "odom_frame": "r2/odom",
                       "joint_names": ["a", "bb", "ccc", "dddd"]}, {})
    return [
        ("DriverEncounterS", lambda: messages.new_encounters(t.EncounterV, t.Encounter,
                                                             s.frame_id),
         messages.encounter_fields(t.stamp, t.status_field, t.header_seq)),
        ("odom", lambda: messages.new_odometry(t.Odometry(), s),
         messages.odometry_fields(t.stamp, t.header_seq)),
        ("tf", lambda: t.TFMessage(transforms=[messages.new_transform(t.TransformStamped(), s)]),
         messages.transform_fields(t.stamp)),
        ("joint_states", lambda: messages.new_joints(t.JointState(), s),
         messages.joint_fields(t.stamp, t.header_seq, 4)),
    ]


@pytest.mark.parametrize("kind", range(4))
def test_a_template_is_the_serializers_own_bytes(kind: int) -> None:
    name, make, fields = kinds()[kind]
    t = types()
    template = packed.Template(make(), fields, t.serialize)
    rng = random.Random(20261218 + kind)
    for _ in range(RUNS):
        values: Dict[str, Any] = {}
        for _, code, key in fields:
            values.setdefault(key, value(code, rng))
        msg = make()
        for path, _, key in fields:
            packed.set_field(msg, path, values[key])
        assert same(template.fill(values), msg), (name, values)


def same(data: bytes, msg: Any) -> bool:
    """``data`` is ``msg`` serialized, as its subscribers read it."""
    if not ROS2:
        return data == types().serialize(msg)
    from rclpy.serialization import deserialize_message
    back = deserialize_message(data, type(msg))
    return back == msg and len(data) == len(types().serialize(msg))


def test_a_field_that_is_not_a_fixed_number_is_refused() -> None:
    t = types()
    with pytest.raises(packed.LayoutError):       # a string's length changes the layout
        packed.Template(t.Odometry(), [("child_frame_id", "d", "id")], t.serialize)


def test_a_field_added_to_a_layout_is_asked_for_by_name_and_shifts_nothing() -> None:
    """twist.linear.y, added at the end of odometry's list, is serialized between
    linear.x and angular.z: nothing after it moves, and leaving it out is said."""
    t = types()
    s = make_settings({}, {})
    fields = messages.odometry_fields(t.stamp, t.header_seq)
    more = fields + [("twist.twist.linear.y", "d", "vy")]
    template = packed.Template(messages.new_odometry(t.Odometry(), s), more, t.serialize)
    st = OdomState(1.5, -2.0, 0.3, 0.25, -0.5, (0.0,) * 4, (0.0,) * 4)
    values = messages.odometry_values(7, 12, 34, st, messages.yaw_quaternion(st.theta))
    with pytest.raises(KeyError):            # the new field's value not given: said
        template.fill(values)
    msg = messages.new_odometry(t.Odometry(), s)
    for path, _, key in more:
        packed.set_field(msg, path, dict(values, vy=0.5)[key])
    assert same(template.fill(dict(values, vy=0.5)), msg)
    assert msg.twist.twist.angular.z == -0.5 and msg.pose.pose.position.y == -2.0


def test_runs_of_adjacent_numbers_are_one_pack_each() -> None:
    out = packed.runs([0, 4, 8, 20, 28], ["i", "I", "d", "d", "H"])
    assert [(at, first, last) for _, at, first, last in out] == [(0, 0, 3), (20, 3, 5)]


def test_a_run_goes_on_over_zero_bytes_and_stops_at_any_other() -> None:
    base = bytes(8) + b"\x01" + bytes(11) + bytes(8)
    out = packed.runs([0, 12, 20], ["i", "d", "d"], base)
    assert [(at, first, last) for _, at, first, last in out] == [(0, 0, 1), (12, 1, 3)]
    buf = bytearray(base)
    for pack, at, first, last in out:
        pack(buf, at, *[7, 2.5, -1.0][first:last])
    assert bytes(buf) == struct.pack("<i4xBxxxdd", 7, 1, 2.5, -1.0)
