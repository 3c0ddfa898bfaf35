"""The link layer against the emulator: frames both ways, reconnects, errors, shutdown."""
from __future__ import annotations

import errno
import logging
import time
from typing import List

import pytest
import serial

from helpers import holds_for, wait_until
from mctrl_node.core import link as lk
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator


class Recorder:
    def __init__(self) -> None:
        self.frames: List[p.Feedback] = []
        self.states: List[bool] = []

    def frame(self, fb: p.Feedback, t: float) -> None:
        self.frames.append(fb)

    def state(self, up: bool) -> None:
        self.states.append(up)


@pytest.fixture
def rec() -> Recorder:
    return Recorder()


def make(path: str, rec: Recorder, **kw) -> lk.SerialLink:
    return lk.SerialLink(path, on_frame=rec.frame, on_connection=rec.state, **kw)


def test_reads_feedback_and_writes_commands(emu: emulator.Emulator, rec: Recorder) -> None:
    ln = make(emu.path, rec)
    ln.start()
    try:
        assert wait_until(lambda: len(rec.frames) >= 3, 3.0)
        assert ln.write(p.encode_command(12, 34))
        assert emu.wait_for(lambda: emu.last_command() is not None
                            and emu.last_command().right_rpm == 34, 2.0)
        assert rec.states == [True] and ln.connected
    finally:
        ln.close()


def test_close_writes_the_final_frame_then_nothing(emu: emulator.Emulator, rec: Recorder) -> None:
    ln = make(emu.path, rec)
    ln.start()
    assert wait_until(lambda: ln.connected, 3.0)
    assert ln.close(final=p.stop_frame())
    assert emu.wait_for(lambda: len(emu.received) == 1, 1.0)
    assert not ln.write(p.encode_command(100, 100))
    assert not ln._thread.is_alive()
    assert holds_for(lambda: len(emu.received) == 1, 0.1)
    assert [r.command for r in emu.received_since(0.0)] == [p.decode_command(p.stop_frame())]


class DrainFails:
    """A port that takes the bytes, then fails to drain them: a pty whose other end just
    went, or a USB adapter unplugged as the stop frame goes out."""

    def __init__(self) -> None:
        self.written = b""
        self.closed = False

    def write(self, data: bytes) -> int:
        self.written += data
        return len(data)

    def flush(self) -> None:
        import termios
        raise termios.error(5, "Input/output error")

    def cancel_read(self) -> None:
        pass

    def close(self) -> None:
        self.closed = True


def test_a_port_that_fails_to_drain_the_stop_frame_is_a_failed_write(rec: Recorder) -> None:
    ln = make("/dev/unused", rec)
    port = DrainFails()
    ln.adopt(port)
    assert ln.close(final=p.stop_frame()) is False        # reported, not raised
    assert port.written == p.stop_frame() and port.closed
    assert ln.stats.write_failures == 1


def test_close_is_prompt_while_the_reader_blocks(emu: emulator.Emulator, rec: Recorder) -> None:
    emu.faults.silent = True
    ln = make(emu.path, rec, read_timeout=5.0)   # only cancel_read() can end this read
    ln.start()
    assert wait_until(lambda: ln.connected, 3.0)
    assert holds_for(lambda: ln.connected, 0.1)   # by then the reader is in its read
    t0 = time.monotonic()
    ln.close()
    assert time.monotonic() - t0 < 1.0
    assert not ln._thread.is_alive()


def test_missing_port_is_explained_once_and_retried(tmp_path, rec: Recorder, caplog) -> None:
    path = str(tmp_path / "ttyLATER")
    log = logging.getLogger("test.link.missing")
    ln = make(path, rec, retry_interval=0.2, logger=log)
    with caplog.at_level(logging.INFO, logger="test.link.missing"):
        ln.start()
        try:
            def logged_errors() -> list:
                return [r for r in caplog.records if r.levelno >= logging.ERROR]
            assert wait_until(logged_errors, 3.0)
            assert holds_for(lambda: len(logged_errors()) == 1, 0.7)   # retries, said once
            errors = logged_errors()
            assert path in errors[0].getMessage() and "does not exist" in errors[0].getMessage()
            emu = emulator.Emulator(link_path=path).start()
            try:
                assert wait_until(lambda: len(rec.frames) > 0, 3.0)
            finally:
                emu.stop()
        finally:
            ln.close()


def test_unplug_then_replug_resumes(emu: emulator.Emulator, rec: Recorder) -> None:
    ln = make(emu.path, rec, retry_interval=0.2)
    ln.start()
    try:
        assert wait_until(lambda: len(rec.frames) > 0, 3.0)
        emu.unplug()
        assert wait_until(lambda: not ln.connected, 2.0)
        assert not ln.write(p.stop_frame())
        time.sleep(0.5)   # pacing: the adapter stays out for 0.5 s
        emu.replug()
        t0 = time.monotonic()
        n = len(rec.frames)
        assert wait_until(lambda: len(rec.frames) > n, 3.0)
        assert time.monotonic() - t0 < 2.0
        assert rec.states == [True, False, True]
        assert ln.stats.disconnects == 1 and ln.stats.connects == 2
    finally:
        ln.close()


def test_second_opener_is_refused_with_a_clear_reason(emu: emulator.Emulator,
                                                      rec: Recorder) -> None:
    first = make(emu.path, rec)
    first.start()
    try:
        assert wait_until(lambda: first.connected, 3.0)
        second = make(emu.path, Recorder())
        with pytest.raises(lk.LinkError, match="in use by another program"):
            second.open_once()
        n = len(rec.frames)
        assert wait_until(lambda: len(rec.frames) > n + 2, 2.0)   # the first is unharmed
    finally:
        first.close()


@pytest.mark.parametrize("err,needle", [
    (serial.SerialException(errno.ENOENT, "could not open port /dev/ttyUSB9: No such file"),
     "does not exist"),
    (serial.SerialException(errno.EACCES, "could not open port /dev/ttyUSB9: Permission denied"),
     "dialout group"),
    (serial.SerialException(errno.EAGAIN, "Could not exclusively lock port /dev/ttyUSB9"),
     "in use by another program"),
    (serial.SerialException(errno.EBUSY, "could not open port: Device or resource busy"),
     "in use by another program"),
    (serial.SerialException(errno.EIO, "could not open port: I/O error"),
     "cannot open serial port"),
])
def test_open_errors_say_what_to_do(err: Exception, needle: str) -> None:
    text = lk.explain_open_error("/dev/ttyUSB9", err)
    assert needle in text and "/dev/ttyUSB9" in text and "\n" not in text


def test_not_a_tty_is_explained(tmp_path, rec: Recorder) -> None:
    f = tmp_path / "plainfile"
    f.write_bytes(b"")
    ln = make(str(f), rec)
    with pytest.raises(lk.LinkError, match=str(f)):
        ln.open_once()


def test_write_frame_keeps_every_byte_when_the_line_backs_up() -> None:
    """A port nobody reads fills; the partial writes lose and repeat nothing, and the
    write that cannot finish raises pyserial's timeout (the link counts it, not crashes)."""
    import os
    import tty
    master, slave = os.openpty()
    tty.setraw(slave)
    ser = serial.Serial(os.ttyname(slave), write_timeout=0.05)
    sent = bytearray()
    try:
        with pytest.raises(serial.SerialTimeoutException):
            for i in range(100000):
                frame = p.encode_command(i % 1000, -(i % 1000))
                lk.write_frame(ser, frame)
                sent += frame
        assert len(sent) > 10 * p.CMD_LEN           # it did write before it filled
        os.set_blocking(master, False)
        got = bytearray()
        while True:
            try:
                chunk = os.read(master, 65536)
            except BlockingIOError:
                break
            if not chunk:
                break
            got += chunk
        assert bytes(got[:len(sent)]) == bytes(sent)  # in order, nothing lost or repeated
    finally:
        ser.close()
        os.close(slave)
        os.close(master)


def test_a_frame_callback_that_faults_drops_that_frame_and_the_reader_goes_on(
        emu: emulator.Emulator) -> None:
    seen: List[p.Feedback] = []
    caught: List[BaseException] = []

    def frame(fb: p.Feedback, t: float) -> None:
        if len(seen) == 2 and not caught:
            seen.append(fb)
            raise IndexError("tuple index out of range")
        seen.append(fb)
    ln = lk.SerialLink(emu.path, on_frame=frame, on_fault=caught.append)
    ln.start()
    try:
        assert wait_until(lambda: len(seen) >= 10, 3.0)
        assert [type(e) for e in caught] == [IndexError] and ln.connected and not ln.fault
        assert ln.write(p.encode_command(5, 5))
    finally:
        ln.close()


def test_without_a_fault_handler_the_first_fault_sends_a_stop_and_ends_the_link(
        emu: emulator.Emulator) -> None:
    """The field tools' link: no tool reads on blind."""
    def frame(fb: p.Feedback, t: float) -> None:
        raise KeyError("boom")
    ln = lk.SerialLink(emu.path, on_frame=frame, logger=logging.getLogger("test.link"))
    ln.open_once()
    assert ln.write(p.encode_command(200, 200))
    ln.start()
    assert wait_until(lambda: ln.closed, 3.0)
    assert ln.fault == "KeyError: 'boom'"
    assert emu.wait_for(lambda: emu.last_command() is not None and
                        emu.last_command().is_stop, 2.0)
    assert wait_until(lambda: not ln._thread.is_alive(), 2.0)
    assert ln.close(final=p.encode_command(300, 300))    # the first close's stop frame
    assert emu.last_command().is_stop
