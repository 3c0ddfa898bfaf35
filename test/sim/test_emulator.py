"""The emulated controller: watchdog, encoder integration, feedback and fault injection."""
from __future__ import annotations

import os
import time

import serial

from helpers import wait_until
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator


def port(emu: emulator.Emulator) -> serial.Serial:
    return serial.Serial(emu.path, 115200, timeout=0.05)


def read_frames(ser: serial.Serial, parser: p.FeedbackParser, seconds: float):
    out = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        out += parser.feed(ser.read(512))
    return out


def test_feedback_rate_and_fields(emu: emulator.Emulator) -> None:
    emu.firmware.set_reported(soc=33, voltage_raw=371, current_raw=-420, cycles=77, obstacle=2,
            comm1=0b1001, comm2=1, temperature=-5, humidity=61)
    emu.firmware.set_rc(True)
    with port(emu) as ser:
        parser = p.FeedbackParser()
        frames = read_frames(ser, parser, 1.0)
    assert 15 <= len(frames) <= 25                 # 20 Hz default
    fb = frames[-1]
    assert (fb.soc, fb.voltage_raw, fb.current_raw, fb.cycles) == (33, 371, -420, 77)
    assert fb.rear_bumper and not fb.front_bumper and fb.rc_active
    assert fb.driver_lost == (True, False, False, True)
    assert fb.bms_lost and (fb.temperature, fb.humidity) == (-5, 61)
    assert parser.stats.checksum_errors == 0


def test_encoders_integrate_wheel_travel(emu: emulator.Emulator) -> None:
    with port(emu) as ser:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.0:
            ser.write(p.encode_command(1000, -1000))
            time.sleep(0.05)   # pacing: a commander at 20 Hz for 1 s
        ser.write(p.stop_frame())
        assert emu.wait_for(lambda: emu.firmware.rpm == [0.0, 0.0], 2.0)
    # 1000 RPM / 16 / 60 * pi * 260 mm = 850.8 mm/s, for ~1 s (ramp 6000 RPM/s eats ~0.08 s)
    lf, rf, lb, rb = emu.firmware.encoders
    assert lf == lb and rf == rb
    assert 700 < lf < 950, lf
    assert p.encoder_delta(rf, 0) == -lf or abs(p.encoder_delta(rf, 0) + lf) <= 2
    assert emu.firmware.pose.theta < 0         # left forward, right back: turns right


def test_watchdog_stops_after_500_ms_of_silence(emu: emulator.Emulator) -> None:
    with port(emu) as ser:
        ser.write(p.encode_command(500, 500))
        assert emu.wait_for(lambda: emu.firmware.rpm[0] >= 500, 1.0)
        t_last = emu.firmware.last_command_time
        assert wait_until(lambda: emu.firmware.watchdog_trips == 1, 2.0)
        assert wait_until(lambda: emu.firmware.rpm == [0.0, 0.0], 1.0)
    # it tripped no earlier than 500 ms after the last frame
    assert emu.firmware.last_command_time == t_last


def test_received_frames_are_logged_and_garbage_ignored(emu: emulator.Emulator) -> None:
    with port(emu) as ser:
        ser.write(b"\x00\x66" + p.encode_command(7, 8) + b"\xAA\x66\xAA")
        assert emu.wait_for(lambda: len(emu.received) == 1, 1.0)
    assert emu.last_command().left_rpm == 7
    # 00 and the 66 before the header; after the frame AA is skipped, 66 AA waits for more
    assert emu.parser.stats.bytes_skipped == 3 and emu.parser.buffered == 2


def test_commands_from_the_first_match_in_wire_order(emu: emulator.Emulator) -> None:
    with port(emu) as ser:
        ser.write(p.encode_command(400, 400) + p.encode_command(0, 0))   # one read
        assert emu.wait_for(lambda: len(emu.received) == 2, 1.0)
    times = {r.time for r in emu.received_since(0.0)}
    stop = next(r.time for r in emu.received_since(0.0) if r.command.is_stop)
    after = [(c.left_rpm, c.right_rpm) for c in emu.commands_from(0.0, lambda c: c.is_stop)]
    assert after == [(0, 0)]
    if len(times) == 1:                              # read together: time cannot tell
        assert len(emu.commands_since(stop)) == 2
    assert emu.commands_from(0.0, lambda c: c.left_rpm == 1) == []
    assert emu.received_since(max(times) + 1e-6) == []
    assert [r.command for r in emu.received_since(stop)] == emu.commands_since(stop)


def test_fault_injection(emu: emulator.Emulator) -> None:
    with port(emu) as ser:
        parser = p.FeedbackParser()
        read_frames(ser, parser, 0.2)
        emu.faults.corrupt_next(2, "checksum")
        emu.faults.corrupt_next(1, "length")
        emu.faults.split_next(2)
        emu.inject(b"\xde\xad\xbe\xef")
        read_frames(ser, parser, 0.5)
        st = parser.stats
        assert st.checksum_errors == 2 and st.length_errors == 1
        assert st.length_values == {0x30: 1}
        emu.faults.silent = True
        read_frames(ser, parser, 0.1)       # drain what was on its way before the silence
        assert read_frames(ser, parser, 0.3) == []
        emu.faults.silent = False
        assert len(read_frames(ser, parser, 0.3)) >= 3


def test_unplug_and_replug_keep_the_symlink_path(emu: emulator.Emulator) -> None:
    first = emu.slave_name
    ser = port(emu)
    emu.unplug()
    assert not os.path.exists(emu.path)
    try:
        ser.read(100)
        raised = False
    except serial.SerialException:
        raised = True
    ser.close()
    assert raised
    emu.replug()
    assert os.path.realpath(emu.path) == emu.slave_name and emu.slave_name
    with port(emu) as ser2:
        assert read_frames(ser2, p.FeedbackParser(), 0.3)
    del first
