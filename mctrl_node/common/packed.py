"""Per-frame messages serialized once, then only their numbers rewritten in place.

ROS-free. Serializing a message (rclpy's conversion to C and CDR, rospy's genpy packing)
was most of what a feedback frame cost the node (docs/performance.md, "Measured
choices"). The per-frame messages keep their layout from frame to frame (the same frame
ids, covariances, joint names, lengths) and only numbers change. A ``Template`` is the
generation's own serializer's output for a sample message, with the byte offset of
each number that changes: found once by serializing sentinel values, so the layout
(ROS 1's packed little-endian, ROS 2's aligned CDR) is never written down here. Per
frame: one ``struct.pack_into`` and a copy of the bytes, which rclpy publishes as a
serialized message and rospy writes as a message's ``serialize()`` would.

Each number has a name, and ``fill`` takes the values by name: a field added to a
message's layout is a name its caller must give (a KeyError at the first frame, not a
shift of every value after it), and the order of the layout is the serializer's, found
here, never the author's to keep. (Measured: a dict literal of the values and one
``itemgetter`` cost what the positional list did.)
"""
from __future__ import annotations

import struct
from operator import itemgetter
from typing import Any, Callable, List, Mapping, Sequence, Tuple

#: Sentinels whose every byte is non-zero, so that they are found where they are put.
SENTINELS = {"d": 1.234567890123e-250, "i": 0x5B4C3D2E, "I": 0x5B4C3D2E, "H": 0x5B4C,
             "q": 0x5B4C3D2E1F607182}
#: The numbers of a template: (attribute path such as ``cnt[2].header.stamp.sec``,
#: struct code, the name its value is given by; several paths may share a name).
Fields = Sequence[Tuple[str, str, str]]


class LayoutError(ValueError):
    """A field that cannot be patched in place: not found once, or not fixed-size."""


def _step(obj: Any, part: str) -> Any:
    name, _, index = part.partition("[")
    obj = getattr(obj, name)
    return obj[int(index[:-1])] if index else obj


def _resolve(msg: Any, path: str) -> Tuple[Any, str, int]:
    """What holds the last part of ``path``: (object, attribute, -1) or (sequence of
    the attribute ``name[i]``, its name, i)."""
    parts = path.split(".")
    obj = msg
    for part in parts[:-1]:
        obj = _step(obj, part)
    name, _, index = parts[-1].partition("[")
    return (getattr(obj, name), name, int(index[:-1])) if index else (obj, name, -1)


def set_field(msg: Any, path: str, value: Any) -> None:
    obj, name, index = _resolve(msg, path)
    if index < 0:
        setattr(obj, name, value)
    else:
        obj[index] = value


def get_field(msg: Any, path: str) -> Any:
    obj, name, index = _resolve(msg, path)
    return getattr(obj, name) if index < 0 else obj[index]


class Template:
    """``msg`` serialized by ``serialize``, its ``fields`` rewritten per ``fill``."""

    def __init__(self, msg: Any, fields: Fields, serialize: Callable[[Any], bytes]) -> None:
        base = serialize(msg)
        self._buf = bytearray(base)
        placed: List[Tuple[int, str, str]] = []
        for path, code, name in fields:
            kept = get_field(msg, path)
            if isinstance(kept, bool) or not isinstance(kept, (int, float)):
                raise LayoutError("{} is not a number".format(path))
            sentinel = SENTINELS[code]
            set_field(msg, path, sentinel)
            marked = serialize(msg)
            set_field(msg, path, kept)
            placed.append((_offset(base, marked, struct.pack("<" + code, sentinel), path),
                           code, name))
        placed.sort()
        #: The names ``fill`` takes, each once.
        self.names = frozenset(name for _, _, name in placed)
        names = [name for _, _, name in placed]
        self._values = itemgetter(*names) if len(names) > 1 else lambda v: (v[names[0]],)
        self._runs = runs([at for at, _, _ in placed], [code for _, code, _ in placed],
                          bytes(base))

    def fill(self, values: Mapping[str, Any]) -> bytes:
        """The serialized message with each field's value, taken from ``values`` by the
        field's name (a name missing: KeyError; values no field names are not used)."""
        ordered = self._values(values)
        buf = self._buf
        for pack, at, first, last in self._runs:
            pack(buf, at, *ordered[first:last])
        return bytes(buf)


def _offset(base: bytes, marked: bytes, packed: bytes, path: str) -> int:
    """Where ``packed`` (a sentinel) is in ``marked`` and not in ``base``: exactly once."""
    found = []
    at = marked.find(packed)
    while at >= 0:
        if base[at:at + len(packed)] != packed:
            found.append(at)
        at = marked.find(packed, at + 1)
    if len(marked) != len(base) or len(found) != 1:
        raise LayoutError("{} is not a fixed-size number found once".format(path))
    return found[0]


def runs(offsets: List[int], codes: List[str],
         base: bytes = b"") -> List[Tuple[Any, int, int, int]]:
    """The fields as runs of numbers, each one ``pack_into``: (pack_into, offset, first
    value, end). A run goes on over a gap whose bytes are all zero in ``base`` (the
    template: an unmeasured axis, a zero orientation), packed as pad bytes, which
    ``struct`` writes as zeros; any other gap ends it (padding would overwrite it)."""
    out = []
    first = 0
    fmt = "<"
    for i in range(1, len(offsets) + 1):
        fmt += codes[i - 1]
        end = offsets[i - 1] + struct.calcsize("<" + codes[i - 1])
        if i < len(offsets) and _zeros(base, end, offsets[i]):
            fmt += "{}x".format(offsets[i] - end) if offsets[i] > end else ""
            continue
        out.append((struct.Struct(fmt).pack_into, offsets[first], first, i))
        first, fmt = i, "<"
    return out


def _zeros(base: bytes, start: int, end: int) -> bool:
    """Whether ``base[start:end]`` is there and all zero (nothing, when they meet)."""
    return start == end or (start < end <= len(base) and not any(base[start:end]))


class Prebuilt:
    """Bytes that rospy sends as a message: its publisher calls ``serialize(buffer)``
    and, with no ``_has_header``, leaves the header (seq included) as the bytes have it."""

    _has_header = False
    __slots__ = ("data",)

    def __init__(self, data: bytes) -> None:
        self.data = data

    def serialize(self, buff: Any) -> None:
        buff.write(self.data)
