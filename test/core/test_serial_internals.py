"""pyserial's internals the link relies on (docs/development.md, "Internals we rely
on"): if an upgrade removes one, this fails with its name."""
from __future__ import annotations

import os

import serial

WHY = "{} is gone from pyserial: core/link.py's read_burst needs it for one select and one " \
      "read per burst (docs/development.md, Internals we rely on)"


def test_a_posix_serial_port_has_its_fd_and_abort_pipe() -> None:
    master, slave = os.openpty()
    try:
        ser = serial.Serial(os.ttyname(slave), 115200, timeout=0)
        try:
            assert isinstance(getattr(ser, "fd", None), int), WHY.format("Serial.fd")
            assert isinstance(getattr(ser, "pipe_abort_read_r", None), int), \
                WHY.format("Serial.pipe_abort_read_r")
            assert callable(getattr(ser, "cancel_read", None)), WHY.format("Serial.cancel_read")
        finally:
            ser.close()
    finally:
        os.close(master)
        os.close(slave)
