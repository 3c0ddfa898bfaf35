"""``mctrl-sim``: run the emulated controller until Ctrl-C (no ROS needed)."""
from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from typing import List, Optional

from ..core import chassis, protocol
from . import emulator


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="mctrl-sim",
        description="Emulated F407 motion controller on a pseudo-terminal. Prints the tty "
                    "to give the node, e.g. rosrun MCtrlNode MCtrlNode <tty> 115200 1 1")
    p.add_argument("--link", metavar="PATH",
                   help="also make PATH a symlink to the tty (stable across restarts)")
    p.add_argument("--rate", type=float, default=emulator.FEEDBACK_RATE,
                   help="feedback frames per second (default %(default)s)")
    p.add_argument("--gear-ratio", type=float, default=chassis.GEAR_RATIO,
                   help="gearbox ratio (default %(default)s)")
    p.add_argument("--wheel-diameter", type=float, default=chassis.WHEEL_DIAMETER,
                   help="wheel diameter in m (default %(default)s)")
    p.add_argument("--wheel-separation", type=float, default=chassis.WHEEL_SEPARATION,
                   help="track width in m, for the true pose (default %(default)s)")
    p.add_argument("--length-byte", type=lambda s: int(s, 0),
                   default=protocol.FEEDBACK_LENGTH_DEFAULT,
                   help="length byte of feedback frames (default 0x%(default)02X)")
    p.add_argument("--status", action="store_true",
                   help="print the commanded and actual RPM once a second")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    # roslaunch appends __name:=... and __log:=...; they are not ours.
    args = build_parser().parse_args([a for a in argv if ":=" not in a])
    if args.rate <= 0:
        print("mctrl-sim: --rate must be > 0", file=sys.stderr)
        return 2
    if args.link and os.path.exists(args.link) and not os.path.islink(args.link):
        print("mctrl-sim: --link {} exists and is not a symlink; choose another path"
              .format(args.link), file=sys.stderr)
        return 2
    emu = emulator.Emulator(feedback_rate=args.rate, gear_ratio=args.gear_ratio,
                            wheel_diameter=args.wheel_diameter,
                            wheel_separation=args.wheel_separation,
                            length_byte=args.length_byte, link_path=args.link)
    done = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: done.set())
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    path = emu.start().path
    print(path, flush=True)
    print("mctrl-sim: controller emulated on {} (tty {}); Ctrl-C to stop".format(
        path, emu.slave_name), file=sys.stderr, flush=True)
    try:
        while not done.wait(1.0):
            if args.status:
                fw = emu.firmware
                cmd = fw.command
                print("cmd L {:5d} R {:5d}  actual L {:7.1f} R {:7.1f}  enc {}".format(
                    cmd.left_rpm if cmd else 0, cmd.right_rpm if cmd else 0,
                    fw.rpm[0], fw.rpm[1], " ".join(str(e) for e in fw.encoders)),
                    file=sys.stderr, flush=True)
    finally:
        emu.stop()
    return 0
