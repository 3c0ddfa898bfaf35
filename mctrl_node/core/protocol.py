"""The F407 motion controller's serial protocol: bytes <-> frames.

Pure functions and a streaming parser; no I/O and no ROS, so the node, the link, the
controller emulator, the field tools and the tests all share one definition of the wire.
Byte layout, units and the decisions where the vendor's manual is silent:
``docs/protocol.md``. All multi-byte fields are big-endian.
"""
from __future__ import annotations

import math
import struct
from typing import (
    Callable,
    Dict,
    Generic,
    Iterable,
    List,
    NamedTuple,
    Optional,
    Tuple,
    TypeVar,
    Union,
)

from . import chassis

BAUD_DEFAULT = 115200
#: Bits per byte on the wire at 8N1 (start + 8 data + stop).
BITS_PER_BYTE = 10

# --- control frame: host -> controller -------------------------------------------------
HEAD_CMD = b"\x66\xAA"
CMD_LEN = 14
CMD_LENGTH_BYTE = 0x0B
RPM_MIN = -3500
RPM_MAX = 3500

CTRL_FRONT_BUMPER = 0x01
CTRL_REAR_BUMPER = 0x02

MOTOR_STOP = 0b00
MOTOR_RUN = 0b01
MOTOR_FREE = 0b11
#: Not described by the manual: never sent, only named when seen.
MOTOR_UNDOCUMENTED = 0b10
MOTOR_STATES = frozenset({MOTOR_STOP, MOTOR_RUN, MOTOR_FREE})
LEFT_STATE_SHIFT = 0
RIGHT_STATE_SHIFT = 2
STATE_MASK = 0b11

# --- feedback frame: controller -> host ------------------------------------------------
HEAD_FB = b"\x88\xBB"
FEEDBACK_LEN = 52
#: The manual says 0x2D, its table implies 0x31; both are accepted (docs/protocol.md 5.1).
FEEDBACK_LENGTH_BYTES = frozenset({0x2D, 0x31})
FEEDBACK_LENGTH_DEFAULT = 0x2D

OBST_FRONT = 0x01
OBST_REAR = 0x02
COMM1_DRIVER_BITS = (0x01, 0x02, 0x04, 0x08)  # LF, RF, LB, RB: 1 = communication lost
COMM1_RC = 0x10
COMM1_DRIVERS = sum(COMM1_DRIVER_BITS)
#: ``Feedback.driver_lost`` for each value of comm1's driver bits (read every frame).
DRIVERS_LOST: Dict[int, Tuple[bool, bool, bool, bool]] = {
    bits: tuple(bool(bits & bit) for bit in COMM1_DRIVER_BITS)  # type: ignore[misc]
    for bits in range(COMM1_DRIVERS + 1) if bits & ~COMM1_DRIVERS == 0}
COMM2_BMS = 0x01
COMM2_SENSOR1 = 0x02

ENCODER_MODULUS = 1 << 32
ENCODER_HALF = ENCODER_MODULUS // 2

# Precompiled layouts; the checksum byte is handled apart from the body.
_CMD_BODY = struct.Struct(">2sBBBhh4x")
_FB_BODY = struct.Struct(">2sB4I12xBHhH2xBBBbB6x")
assert _CMD_BODY.size == CMD_LEN - 1
assert _FB_BODY.size == FEEDBACK_LEN - 1


#: What frames are cut from: a bytes object, or the parser's buffer.
Bytes = Union[bytes, bytearray]


def checksum(body: Bytes) -> int:
    """Low 8 bits of the sum of ``body`` (every byte of a frame before its checksum)."""
    return sum(body) & 0xFF


def clamp_rpm(rpm: float) -> int:
    """Round ``rpm`` to a whole RPM inside the protocol range; never wraps past int16.

    Raises ValueError for NaN or infinity: there is no sane speed to send for them.
    """
    if not math.isfinite(rpm):
        raise ValueError("RPM must be finite, got {!r}".format(rpm))
    return int(max(RPM_MIN, min(RPM_MAX, round(rpm))))


def motor_state_for(rpm: int, idle: int = MOTOR_STOP) -> int:
    """The motor driver state for a side: run when it turns, ``idle`` when at 0."""
    return MOTOR_RUN if rpm != 0 else idle


class Command(NamedTuple):
    """A decoded control frame."""

    control: int
    left_state: int
    right_state: int
    left_rpm: int
    right_rpm: int

    @property
    def front_bumper_enabled(self) -> bool:
        return bool(self.control & CTRL_FRONT_BUMPER)

    @property
    def rear_bumper_enabled(self) -> bool:
        return bool(self.control & CTRL_REAR_BUMPER)

    def encode(self) -> bytes:
        """This command as a frame again (reserved bits as zero)."""
        return encode_command(self.left_rpm, self.right_rpm, left_state=self.left_state,
                              right_state=self.right_state,
                              front_bumper=self.front_bumper_enabled,
                              rear_bumper=self.rear_bumper_enabled)

    @property
    def is_stop(self) -> bool:
        """Both sides at 0 RPM and not running."""
        return (self.left_rpm == 0 and self.right_rpm == 0
                and self.left_state != MOTOR_RUN and self.right_state != MOTOR_RUN)


def encode_command(left_rpm: float, right_rpm: float, *,
                   left_state: Optional[int] = None, right_state: Optional[int] = None,
                   front_bumper: bool = True, rear_bumper: bool = True) -> bytes:
    """Build the 14-byte control frame.

    RPM is clamped to RPM_MIN..RPM_MAX. A side's state defaults to run when its RPM is
    non-zero and Stop (braked) when it is 0.
    """
    left = clamp_rpm(left_rpm)
    right = clamp_rpm(right_rpm)
    ls = motor_state_for(left) if left_state is None else left_state
    rs = motor_state_for(right) if right_state is None else right_state
    if ls not in MOTOR_STATES or rs not in MOTOR_STATES:
        raise ValueError("motor state must be one of MOTOR_STOP, MOTOR_RUN, MOTOR_FREE")
    control = (CTRL_FRONT_BUMPER if front_bumper else 0) | (CTRL_REAR_BUMPER if rear_bumper else 0)
    states = (ls << LEFT_STATE_SHIFT) | (rs << RIGHT_STATE_SHIFT)
    body = _CMD_BODY.pack(HEAD_CMD, CMD_LENGTH_BYTE, control, states, left, right)
    return body + bytes((checksum(body),))


def stop_frame(front_bumper: bool = True, rear_bumper: bool = True) -> bytes:
    """Both sides braked at 0 RPM."""
    return encode_command(0, 0, front_bumper=front_bumper, rear_bumper=rear_bumper)


class Feedback(NamedTuple):
    """A decoded feedback frame, raw fields in wire units (docs/protocol.md section 3)."""

    length_byte: int
    lf_encoder: int
    rf_encoder: int
    lb_encoder: int
    rb_encoder: int
    soc: int            # battery state of charge, %
    voltage_raw: int    # 100 mV
    current_raw: int    # 10 mA, positive = charging
    cycles: int
    obstacle: int
    comm1: int
    comm2: int
    temperature: int    # degC
    humidity: int       # % RH

    @property
    def encoders(self) -> Tuple[int, int, int, int]:
        """LF, RF, LB, RB counts."""
        return (self.lf_encoder, self.rf_encoder, self.lb_encoder, self.rb_encoder)

    @property
    def voltage(self) -> float:
        """Battery voltage in V."""
        return self.voltage_raw * 0.1

    @property
    def current(self) -> float:
        """Battery current in A, positive = charging."""
        return self.current_raw * 0.01

    @property
    def front_bumper(self) -> bool:
        return bool(self.obstacle & OBST_FRONT)

    @property
    def rear_bumper(self) -> bool:
        return bool(self.obstacle & OBST_REAR)

    @property
    def driver_lost(self) -> Tuple[bool, bool, bool, bool]:
        """LF, RF, LB, RB: True where that motor driver lost communication."""
        return DRIVERS_LOST[self.comm1 & COMM1_DRIVERS]

    @property
    def lost_wheels(self) -> Tuple[str, ...]:
        """The names of the wheels (``chassis.WHEELS``) whose motor driver lost
        communication."""
        return tuple(name for name, down in zip(chassis.WHEELS, self.driver_lost) if down)

    @property
    def rc_active(self) -> bool:
        """The hobby RC transmitter has control."""
        return bool(self.comm1 & COMM1_RC)

    @property
    def bms_lost(self) -> bool:
        return bool(self.comm2 & COMM2_BMS)

    @property
    def sensor_lost(self) -> bool:
        """Temperature/humidity sensor 1 lost."""
        return bool(self.comm2 & COMM2_SENSOR1)


def make_feedback(encoders: Iterable[int] = (0, 0, 0, 0), *, soc: int = 100,
                  voltage_raw: int = 400, current_raw: int = 0, cycles: int = 0,
                  obstacle: int = 0, comm1: int = 0, comm2: int = 0, temperature: int = 25,
                  humidity: int = 40, length_byte: int = FEEDBACK_LENGTH_DEFAULT) -> Feedback:
    """A Feedback with plausible defaults; encoders are reduced modulo 2^32."""
    lf, rf, lb, rb = (int(e) % ENCODER_MODULUS for e in encoders)
    return Feedback(length_byte, lf, rf, lb, rb, soc, voltage_raw, current_raw, cycles,
                    obstacle, comm1, comm2, temperature, humidity)


def encode_feedback(fb: Feedback) -> bytes:
    """Build the 52-byte feedback frame (the controller's side; for the emulator and tests)."""
    body = _FB_BODY.pack(HEAD_FB, *fb)
    return body + bytes((checksum(body),))


def decode_feedback(frame: bytes) -> Feedback:
    """Decode one complete feedback frame; ValueError if its framing or checksum fails."""
    if len(frame) != FEEDBACK_LEN or frame[:2] != HEAD_FB:
        raise ValueError("not a {}-byte feedback frame".format(FEEDBACK_LEN))
    if checksum(frame[:-1]) != frame[-1]:
        raise ValueError("feedback checksum mismatch")
    return unpack_feedback(frame)


def decode_command(frame: bytes) -> Command:
    """Decode one complete control frame; ValueError if its framing or checksum fails."""
    if len(frame) != CMD_LEN or frame[:2] != HEAD_CMD or frame[2] != CMD_LENGTH_BYTE:
        raise ValueError("not a {}-byte control frame".format(CMD_LEN))
    if checksum(frame[:-1]) != frame[-1]:
        raise ValueError("control frame checksum mismatch")
    return unpack_command(frame)


_FB_FIELDS = struct.Struct(_FB_BODY.format[:1] + _FB_BODY.format[3:])  # without the header
_make_feedback = Feedback._make


def unpack_feedback(buf: Bytes, offset: int = 0) -> Feedback:
    """The fields of the feedback frame at ``offset``, header and checksum unchecked
    (for the parser, which checked them, and for tools that explain a broken frame)."""
    return _make_feedback(_FB_FIELDS.unpack_from(buf, offset + 2))


def unpack_command(buf: Bytes, offset: int = 0) -> Command:
    """The fields of the control frame at ``offset``, header and checksum unchecked."""
    _, _, control, states, left, right = _CMD_BODY.unpack_from(buf, offset)
    return Command(control, (states >> LEFT_STATE_SHIFT) & STATE_MASK,
                   (states >> RIGHT_STATE_SHIFT) & STATE_MASK, left, right)


def encoder_delta(new: int, old: int) -> int:
    """Counts travelled from ``old`` to ``new``: the difference modulo 2^32 read as int32."""
    return encoder_deltas((new,), (old,))[0]


def encoder_deltas(new: Iterable[int], old: Iterable[int]) -> List[int]:
    """``encoder_delta`` of each pair (a frame's four counts: in one go, per frame)."""
    return [(n - o + ENCODER_HALF) % ENCODER_MODULUS - ENCODER_HALF for n, o in zip(new, old)]


class ParserStats:
    """What a parser consumed and dropped.

    Invariant: ``bytes_in == frames * frame_len + bytes_skipped + buffered``.
    """

    __slots__ = ("bytes_in", "frames", "bytes_skipped", "resyncs", "checksum_errors",
                 "length_errors", "length_values")

    def __init__(self) -> None:
        self.bytes_in = 0
        self.frames = 0
        self.bytes_skipped = 0
        #: Times the stream lost frame alignment (bytes skipped after a good frame or start).
        self.resyncs = 0
        self.checksum_errors = 0
        #: Candidates rejected for their length byte, and the values seen.
        self.length_errors = 0
        self.length_values: Dict[int, int] = {}


T = TypeVar("T")


class _FrameParser(Generic[T]):
    """Streaming parser for fixed-size frames: header, length byte, body, 8-bit sum.

    Feed it any chunking of the stream; it returns the valid frames completed so far.
    After a failed candidate it rescans from the byte after that candidate's header, so a
    valid frame that starts inside a broken one is kept. Between calls it holds less
    than one frame of bytes.
    """

    def __init__(self, head: bytes, frame_len: int, length_bytes: Iterable[int],
                 decode: Callable[[Bytes, int], T]) -> None:
        self._head = head
        self._head0 = head[0]
        self._len = frame_len
        self._lengths = frozenset(length_bytes)
        self._decode = decode
        self._buf = bytearray()
        self._in_sync = True
        self.stats = ParserStats()

    @property
    def buffered(self) -> int:
        """Bytes held for the next call."""
        return len(self._buf)

    def reset(self) -> None:
        """Drop buffered bytes (after a reconnect: they belong to another stream)."""
        self._buf.clear()

    def feed(self, data: bytes) -> List[T]:
        """Consume ``data``; return the frames it completed, in order."""
        st = self.stats
        st.bytes_in += len(data)
        buf = self._buf
        buf += data
        head, flen, lengths, decode = self._head, self._len, self._lengths, self._decode
        out: List[T] = []
        n = len(buf)
        pos = 0
        skipped = 0
        in_sync = self._in_sync
        while True:
            i = buf.find(head, pos)
            if i < 0:
                # Keep a trailing first header byte: the second may come in the next read.
                end = n - 1 if n > pos and buf[n - 1] == self._head0 else n
                if end > pos:
                    skipped += end - pos
                    if in_sync:
                        st.resyncs += 1
                        in_sync = False
                pos = end
                break
            if i > pos:
                skipped += i - pos
                if in_sync:
                    st.resyncs += 1
                    in_sync = False
            if n - i < flen:
                pos = i
                break
            lb = buf[i + 2]
            if lb not in lengths:
                st.length_errors += 1
                st.length_values[lb] = st.length_values.get(lb, 0) + 1
            elif sum(buf[i:i + flen - 1]) & 0xFF != buf[i + flen - 1]:
                st.checksum_errors += 1
            else:
                out.append(decode(buf, i))
                pos = i + flen
                in_sync = True
                continue
            skipped += 1
            if in_sync:
                st.resyncs += 1
                in_sync = False
            pos = i + 1
        self._in_sync = in_sync
        st.bytes_skipped += skipped
        if pos:
            del buf[:pos]
        st.frames += len(out)
        return out


class FeedbackParser(_FrameParser[Feedback]):
    """Streaming parser of the controller's 52-byte feedback frames."""

    def __init__(self, length_bytes: Iterable[int] = FEEDBACK_LENGTH_BYTES) -> None:
        super().__init__(HEAD_FB, FEEDBACK_LEN, length_bytes, unpack_feedback)


class CommandParser(_FrameParser[Command]):
    """Streaming parser of the host's 14-byte control frames (the controller's side)."""

    def __init__(self) -> None:
        super().__init__(HEAD_CMD, CMD_LEN, (CMD_LENGTH_BYTE,), unpack_command)


def frame_time(frame_len: int, baud: int) -> float:
    """Seconds one frame occupies the line at ``baud`` (8N1)."""
    return frame_len * BITS_PER_BYTE / float(baud)


def hexdump(data: bytes) -> str:
    """``66 AA 0B ...``: the form the manual and docs/protocol.md print frames in."""
    return " ".join("{:02X}".format(b) for b in data)
