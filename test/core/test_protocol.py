"""Protocol layer: known values, round trips, a corrupt-input ladder, hypothesis properties."""
from __future__ import annotations

import random
from typing import List

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mctrl_node.core import protocol as p


def h(text: str) -> bytes:
    return bytes.fromhex(text)


# --- control frames: known values ------------------------------------------------------
COMMAND_TABLE = [
    # (left, right, kwargs, expected frame) -- the first two are the worked examples of
    # docs/protocol.md
    (100, 100, {}, "66 AA 0B 03 05 00 64 00 64 00 00 00 00 EB"),
    (0, 0, {}, "66 AA 0B 03 00 00 00 00 00 00 00 00 00 1E"),
    (-100, 100, {}, "66 AA 0B 03 05 FF 9C 00 64 00 00 00 00 22"),
    (3500, -3500, {}, "66 AA 0B 03 05 0D AC F2 54 00 00 00 00 22"),
    (100, 0, {}, "66 AA 0B 03 01 00 64 00 00 00 00 00 00 83"),
    (0, 100, {}, "66 AA 0B 03 04 00 00 00 64 00 00 00 00 86"),
    (0, 0, {"front_bumper": False, "rear_bumper": False},
     "66 AA 0B 00 00 00 00 00 00 00 00 00 00 1B"),
    (0, 0, {"rear_bumper": False}, "66 AA 0B 01 00 00 00 00 00 00 00 00 00 1C"),
    (0, 0, {"left_state": p.MOTOR_FREE, "right_state": p.MOTOR_FREE},
     "66 AA 0B 03 0F 00 00 00 00 00 00 00 00 2D"),
    (1, -1, {}, "66 AA 0B 03 05 00 01 FF FF 00 00 00 00 22"),
]


@pytest.mark.parametrize("left,right,kw,expected", COMMAND_TABLE)
def test_encode_command_known_values(left: int, right: int, kw: dict, expected: str) -> None:
    assert p.hexdump(p.encode_command(left, right, **kw)) == expected


@pytest.mark.parametrize("left,right,kw,expected", COMMAND_TABLE)
def test_decode_command_inverts_encode(left: int, right: int, kw: dict, expected: str) -> None:
    c = p.decode_command(h(expected))
    assert p.hexdump(c.encode()) == expected
    assert (c.left_rpm, c.right_rpm) == (left, right)
    assert c.front_bumper_enabled == kw.get("front_bumper", True)
    assert c.rear_bumper_enabled == kw.get("rear_bumper", True)


def test_stop_frame_is_the_worked_example() -> None:
    assert p.stop_frame() == h("66 AA 0B 03 00 00 00 00 00 00 00 00 00 1E")
    assert p.decode_command(p.stop_frame()).is_stop


@pytest.mark.parametrize("rpm,wire", [
    (3501, 3500), (-3501, -3500), (32767, 3500), (32768, 3500), (65535, 3500),
    (2 ** 31 - 1, 3500), (-(2 ** 31), -3500), (10 ** 12, 3500), (99.6, 100), (-0.4, 0),
])
def test_rpm_is_clamped_never_wrapped(rpm: float, wire: int) -> None:
    c = p.decode_command(p.encode_command(rpm, rpm))
    assert c.left_rpm == c.right_rpm == wire


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_rpm_is_refused(bad: float) -> None:
    with pytest.raises(ValueError):
        p.encode_command(bad, 0)


def test_undocumented_motor_state_is_never_sent() -> None:
    with pytest.raises(ValueError):
        p.encode_command(0, 0, left_state=0b10)
    with pytest.raises(ValueError):
        p.encode_command(0, 0, right_state=7)


def test_motor_state_follows_rpm() -> None:
    c = p.decode_command(p.encode_command(100, 0))
    assert (c.left_state, c.right_state) == (p.MOTOR_RUN, p.MOTOR_STOP)


# --- feedback frames -------------------------------------------------------------------
def test_feedback_known_frame_field_by_field() -> None:
    frame = bytearray(p.FEEDBACK_LEN)
    frame[0:3] = b"\x88\xBB\x2D"
    frame[3:7] = (0x01020304).to_bytes(4, "big")       # LF
    frame[7:11] = (0xFFFFFFFF).to_bytes(4, "big")      # RF
    frame[11:15] = (1000).to_bytes(4, "big")           # LB
    frame[15:19] = (0x80000000).to_bytes(4, "big")     # RB
    frame[19:31] = b"\xEE" * 12                         # reserved: ignored
    frame[31] = 76                                      # BOS %
    frame[32:34] = (545).to_bytes(2, "big")             # 54.5 V
    frame[34:36] = (-1000).to_bytes(2, "big", signed=True)  # -10 A
    frame[36:38] = (1000).to_bytes(2, "big")            # cycles
    frame[38:40] = b"\xEE\xEE"
    frame[40] = 0b11                                    # both bumpers
    frame[41] = 0b10101                                 # LF lost, LB lost, RC
    frame[42] = 0b11                                    # BMS lost, sensor lost
    frame[43] = 0xF6                                    # -10 degC
    frame[44] = 95                                      # % RH
    frame[45:51] = b"\xEE" * 6
    frame[51] = sum(frame[:51]) & 0xFF
    fb = p.decode_feedback(bytes(frame))
    assert fb.encoders == (0x01020304, 0xFFFFFFFF, 1000, 0x80000000)
    assert (fb.soc, fb.voltage_raw, fb.current_raw, fb.cycles) == (76, 545, -1000, 1000)
    assert fb.voltage == pytest.approx(54.5)
    assert fb.current == pytest.approx(-10.0)
    assert fb.front_bumper and fb.rear_bumper
    assert fb.driver_lost == (True, False, True, False)
    assert fb.rc_active and fb.bms_lost and fb.sensor_lost
    assert (fb.temperature, fb.humidity) == (-10, 95)
    assert fb.length_byte == 0x2D
    # reserved bytes are not kept: re-encoding gives zeros there, everything else equal
    again = p.encode_feedback(fb)
    assert again[3:19] == bytes(frame[3:19]) and again[31:38] == bytes(frame[31:38])
    assert again[40:45] == bytes(frame[40:45])


FIELD_VALUES = {
    "soc": [0, 55, 100, 255], "voltage_raw": [0, 360, 545, 65535],
    "current_raw": [-32768, -1000, 0, 1000, 32767], "cycles": [0, 1000, 65535],
    "obstacle": [0, 1, 2, 3, 255], "comm1": [0, 1, 2, 4, 8, 16, 31, 255],
    "comm2": [0, 1, 2, 3, 255], "temperature": [-128, -1, 0, 25, 127],
    "humidity": [0, 50, 100, 255], "length_byte": [0x2D, 0x31],
}


@pytest.mark.parametrize("field", sorted(FIELD_VALUES))
def test_every_feedback_field_round_trips(field: str) -> None:
    for value in FIELD_VALUES[field]:
        fb = p.make_feedback((1, 2, 3, 4), **{field: value})
        assert getattr(p.decode_feedback(p.encode_feedback(fb)), field) == value


@pytest.mark.parametrize("enc", [(0, 0, 0, 0), (1, 2, 3, 4), (2 ** 32 - 1, 0, 2 ** 31, 12345678)])
def test_encoders_round_trip(enc) -> None:
    assert p.decode_feedback(p.encode_feedback(p.make_feedback(enc))).encoders == enc


def test_make_feedback_wraps_encoders() -> None:
    assert p.make_feedback((-1, 2 ** 32, 2 ** 32 + 5, 0)).encoders == (2 ** 32 - 1, 0, 5, 0)


@pytest.mark.parametrize("new,old,delta", [
    (10, 0, 10), (0, 10, -10), (0, 2 ** 32 - 1, 1), (2 ** 32 - 1, 0, -1),
    (5, 2 ** 32 - 5, 10), (2 ** 31 - 1, 0, 2 ** 31 - 1), (2 ** 31, 0, -(2 ** 31)),
])
def test_encoder_delta_modulo_2_32_as_int32(new: int, old: int, delta: int) -> None:
    assert p.encoder_delta(new, old) == delta
    assert p.encoder_deltas((new, 7, new), (old, 7, old)) == [delta, 0, delta]


# --- the streaming parser: ladders ------------------------------------------------------
def frames(n: int, start: int = 0) -> List[bytes]:
    return [p.encode_feedback(p.make_feedback((start + i, 2 * i, 3 * i, 4 * i))) for i in range(n)]


def parse_all(data: bytes, parser: p.FeedbackParser = None) -> List[p.Feedback]:
    parser = parser or p.FeedbackParser()
    return parser.feed(data)


def test_parser_whole_split_and_merged_reads() -> None:
    fs = frames(5)
    stream = b"".join(fs)
    want = [p.decode_feedback(f) for f in fs]
    assert parse_all(stream) == want
    for size in (1, 2, 3, 7, 51, 52, 53, 104, 1000):
        parser = p.FeedbackParser()
        got = []
        for i in range(0, len(stream), size):
            got += parser.feed(stream[i:i + size])
        assert got == want, size
        assert parser.stats.bytes_skipped == 0 and parser.buffered == 0


def test_parser_truncation_ladder() -> None:
    """Every prefix of a frame yields nothing, then the rest completes it."""
    f = frames(1)[0]
    for cut in range(len(f)):
        parser = p.FeedbackParser()
        assert parser.feed(f[:cut]) == []
        assert parser.feed(f[cut:]) == [p.decode_feedback(f)]


def test_parser_corruption_ladder() -> None:
    """Flipping any single byte of a frame makes it rejected (never decoded wrong)."""
    f = frames(1, start=7)[0]
    for i in range(len(f)):
        bad = bytearray(f)
        bad[i] ^= 0x5A
        parser = p.FeedbackParser()
        got = parser.feed(bytes(bad))
        assert got == [], i
        assert parser.stats.frames == 0


def test_parser_garbage_before_between_after() -> None:
    fs = frames(3)
    stream = b"\x00\x01\x88" + fs[0] + b"garbage\xBB\x88" + fs[1] + fs[2] + b"\x88"
    parser = p.FeedbackParser()
    assert parser.feed(stream) == [p.decode_feedback(f) for f in fs]
    assert parser.buffered == 1                     # the trailing 0x88 may start a header
    assert parser.stats.bytes_skipped == 3 + 9
    assert parser.stats.resyncs == 2
    stats = parser.stats
    assert stats.bytes_in == stats.frames * 52 + stats.bytes_skipped + parser.buffered


def test_parser_valid_frame_inside_a_broken_one_is_kept() -> None:
    good = frames(1, start=42)[0]
    broken = frames(1, start=9)[0][:20]            # header + 17 bytes, then cut off
    parser = p.FeedbackParser()
    assert parser.feed(broken + good) == [p.decode_feedback(good)]
    assert parser.stats.checksum_errors == 1
    assert parser.stats.bytes_skipped == 20


def test_parser_truncated_frame_then_new_header() -> None:
    fs = frames(2)
    parser = p.FeedbackParser()
    got = parser.feed(fs[0][:30]) + parser.feed(fs[1])
    assert got == [p.decode_feedback(fs[1])]


def test_parser_counts_bad_checksums_and_length_bytes() -> None:
    good = frames(3)
    bad_sum = bytearray(good[1])
    bad_sum[-1] ^= 1
    bad_len = bytearray(good[2])
    bad_len[2] = 0x30
    bad_len[-1] = p.checksum(bad_len[:-1])
    parser = p.FeedbackParser()
    assert parser.feed(good[0] + bytes(bad_sum) + bytes(bad_len)) == [p.decode_feedback(good[0])]
    assert parser.stats.checksum_errors == 1
    assert parser.stats.length_errors == 1
    assert parser.stats.length_values == {0x30: 1}


def test_parser_length_byte_0x31_and_extra_values() -> None:
    f31 = p.encode_feedback(p.make_feedback((1, 1, 1, 1), length_byte=0x31))
    f40 = p.encode_feedback(p.make_feedback((1, 1, 1, 1), length_byte=0x40))
    assert len(parse_all(f31)) == 1
    assert parse_all(f40) == []
    assert len(p.FeedbackParser(p.FEEDBACK_LENGTH_BYTES | {0x40}).feed(f40)) == 1


@pytest.mark.parametrize("filler", [b"\x00", b"\xFF", b"\x88", b"\x88\xBB", b"\x88\xBB\x2D"])
def test_parser_pathological_floods_stay_bounded(filler: bytes) -> None:
    parser = p.FeedbackParser()
    for _ in range(100):
        assert parser.feed(filler * 100) == []
        assert parser.buffered < p.FEEDBACK_LEN
    st = parser.stats
    assert st.bytes_in == st.bytes_skipped + parser.buffered


@pytest.mark.parametrize("size", [51, 53])
def test_parser_wrong_size_frames_yield_nothing(size: int) -> None:
    f = bytearray(frames(1)[0])
    if size == 51:
        body = f[:50]
    else:
        body = f[:51] + b"\x00"
    body += bytes((sum(body) & 0xFF,))
    parser = p.FeedbackParser()
    assert parser.feed(bytes(body) * 200) == []
    assert parser.buffered < p.FEEDBACK_LEN


def test_command_parser_reads_what_encode_writes() -> None:
    parser = p.CommandParser()
    stream = b"\x00" + p.encode_command(5, -5) + b"\x66" + p.stop_frame()
    got = parser.feed(stream)
    assert [(c.left_rpm, c.right_rpm) for c in got] == [(5, -5), (0, 0)]


def test_decode_feedback_rejects_bad_frames() -> None:
    f = frames(1)[0]
    with pytest.raises(ValueError):
        p.decode_feedback(f[:-1])
    with pytest.raises(ValueError):
        p.decode_feedback(f[:-1] + bytes(((f[-1] + 1) & 0xFF,)))
    with pytest.raises(ValueError):
        p.decode_command(f[:14])


# --- hypothesis properties -------------------------------------------------------------
fb_strategy = st.builds(
    p.make_feedback,
    st.tuples(*[st.integers(0, 2 ** 32 - 1)] * 4),
    soc=st.integers(0, 255), voltage_raw=st.integers(0, 65535),
    current_raw=st.integers(-32768, 32767), cycles=st.integers(0, 65535),
    obstacle=st.integers(0, 255), comm1=st.integers(0, 255), comm2=st.integers(0, 255),
    temperature=st.integers(-128, 127), humidity=st.integers(0, 255),
    length_byte=st.sampled_from(sorted(p.FEEDBACK_LENGTH_BYTES)))
# Garbage without the header's first byte cannot form a false candidate; garbage that can
# is covered by the "any bytes" property below and by the ladders above.
garbage = st.binary(max_size=80).map(lambda b: b.replace(b"\x88", b"\x00"))


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(garbage, fb_strategy), max_size=12), garbage,
       st.lists(st.integers(1, 200), min_size=1, max_size=20))
def test_random_bytes_interleaved_with_frames_yield_exactly_those_frames(items, tail, cuts) -> None:
    stream = b"".join(g + p.encode_feedback(f) for g, f in items) + tail
    parser = p.FeedbackParser()
    got: List[p.Feedback] = []
    pos = 0
    i = 0
    while pos < len(stream):
        n = cuts[i % len(cuts)]
        got += parser.feed(stream[pos:pos + n])
        pos += n
        i += 1
    assert got == [f for _, f in items]
    assert parser.stats.bytes_skipped == sum(len(g) for g, _ in items) + len(tail) - parser.buffered
    assert parser.buffered < p.FEEDBACK_LEN


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.binary(max_size=120), fb_strategy.map(p.encode_feedback)),
                max_size=15))
def test_any_bytes_never_raise_and_only_valid_frames_come_out(chunks) -> None:
    parser = p.FeedbackParser()
    for c in chunks:
        for fb in parser.feed(c):
            frame = p.encode_feedback(fb)
            assert p.decode_feedback(frame) == fb      # checksum and length were valid
            assert fb.length_byte in p.FEEDBACK_LENGTH_BYTES
        assert parser.buffered < p.FEEDBACK_LEN
    st_ = parser.stats
    assert st_.bytes_in == st_.frames * p.FEEDBACK_LEN + st_.bytes_skipped + parser.buffered


def test_seeded_random_stream_with_embedded_frames() -> None:
    rng = random.Random(1234)
    fs = [p.make_feedback((rng.getrandbits(32), rng.getrandbits(32), rng.getrandbits(32),
                           rng.getrandbits(32))) for _ in range(200)]
    parts = []
    for f in fs:
        parts.append(bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 300))))
        parts.append(p.encode_feedback(f))
    got = p.FeedbackParser().feed(b"".join(parts))
    assert got == fs
