"""The core assembled for a node: a claimed port that is not the parameters' own is
released at once and said, never driven; the capture tap says its size cap once."""
from __future__ import annotations

import logging
import os
from typing import List

import serial

from mctrl_node.common.driver import CoreParts, capture_tap
from mctrl_node.core.capture import CaptureWriter
from mctrl_node.core.settings import make_settings


def test_a_claimed_port_other_than_the_parameters_is_released(tmp_path) -> None:
    master, slave = os.openpty()
    said: List[str] = []
    opened = serial.Serial(os.ttyname(slave), 115200, timeout=0)
    s = make_settings({"port": str(tmp_path / "ttyOURS")}, {})
    core = CoreParts(s, lambda fb, t: None, lambda up: None, said.append,
                      logging.getLogger("test.driver"), opened)
    try:
        assert not opened.is_open
        assert len(said) == 1 and "not the one the parameters name" in said[0]
        assert os.ttyname(slave) in said[0] and str(tmp_path / "ttyOURS") in said[0]
    finally:
        core.close()
        os.close(master)
        os.close(slave)


def test_the_capture_tap_says_once_when_the_cap_is_reached(tmp_path) -> None:
    said: List[str] = []
    cap = CaptureWriter(str(tmp_path / "c.cap"), max_bytes=600)
    tap = capture_tap(cap, said.append)
    for _ in range(50):
        tap(">", b"\x66\xaa" * 8)
    cap.close()
    assert len(said) == 1 and "size cap" in said[0]
