#!/usr/bin/env python3
"""Regenerate test/ros/captures/: a capture made from the emulator's firmware model, and
the /DriverEncounterS sequence a node must publish when it is replayed.

    bash dev/rosenv .venv/bin/python test/ros/captures/make_capture.py

Deterministic (no clock, no pty): feedback at 20 Hz and a host commanding at 10 Hz for
6 s, with the faults a field capture holds: a frame with a bad checksum, garbage before
a frame, a frame split across two reads, and a motor driver losing communication.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Tuple

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2]))

from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.core.capture import FROM_CONTROLLER, MAGIC, TO_CONTROLLER, format_chunk  # noqa: E402,E501
from mctrl_node.sim.firmware import Firmware  # noqa: E402

CAPTURE = HERE / "drive.cap"
GOLDEN = HERE / "drive.golden"
#: (until s, left RPM, right RPM)
SCRIPT = [(1.0, 0, 0), (3.0, 600, 600), (4.5, -300, 300), (6.0, 0, 0)]
FEEDBACK_PERIOD = 0.05
COMMAND_PERIOD = 0.1


def command_at(t: float) -> Tuple[int, int]:
    return next((left, right) for until, left, right in SCRIPT if t < until)


def build() -> Tuple[str, str]:
    """The capture's text and the golden sequence's text."""
    fw = Firmware()
    lines = ["{} port=/dev/ttyUSB0 baud=115200 started=made-by-make_capture.py\n".format(MAGIC)]
    golden: List[str] = []
    for k in range(int(SCRIPT[-1][0] / FEEDBACK_PERIOD)):
        t = k * FEEDBACK_PERIOD
        if k % 2 == 0:
            frame = p.encode_command(*command_at(t))
            fw.receive(p.decode_command(frame), t)
            lines.append(format_chunk(t, TO_CONTROLLER, frame))
        fw.advance(t + 0.004)
        fw.set_reported(comm1=0b0100 if 70 <= k < 75 else 0, soc=90 - k // 40)
        fb = fw.feedback()
        frame = p.encode_feedback(fb)
        t_rx = t + 0.005
        if k == 40:                        # a bad checksum: the node must drop it
            lines.append(format_chunk(t_rx, FROM_CONTROLLER, frame[:-1] + bytes([frame[-1] ^ 1])))
            continue
        if k == 50:                        # line noise before a frame
            frame = bytes([0x00, 0x88, 0x13, 0xFF, 0xBB, 0x2D, 0x42]) + frame
        if k == 60:                        # one frame in two reads
            lines.append(format_chunk(t_rx, FROM_CONTROLLER, frame[:20]))
            lines.append(format_chunk(t_rx + 0.002, FROM_CONTROLLER, frame[20:]))
        else:
            lines.append(format_chunk(t_rx, FROM_CONTROLLER, frame))
        golden.append("{} {} {} {} drivers {}\n".format(
            *fb.encoders, "".join("1" if d else "0" for d in fb.driver_lost)))
    return "".join(lines), "".join(golden)


def main() -> int:
    capture, golden = build()
    CAPTURE.write_text(capture)
    GOLDEN.write_text(golden)
    print("wrote {} ({} lines) and {} ({} frames)".format(
        CAPTURE, capture.count("\n"), GOLDEN, golden.count("\n")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
