"""``mctrl-sim``: run the emulated controller until Ctrl-C (no ROS needed).

With ``--replay FILE`` it plays the controller side of a capture instead of its physics
model, from the host's first control frame on, and at the end sets the capture's host
side beside what the host sent this time.
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import time
from typing import List, Optional

from ..core import chassis, protocol
from ..core.capture import CaptureError, load_capture
from ..core.kinematics import Geometry
from . import emulator
from .replay import Replay, compare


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
    p.add_argument("--replay", metavar="FILE",
                   help="play the controller side of a capture (mctrl-tool capture, or the "
                        "node's ~capture) with its timing, from the host's first frame on")
    p.add_argument("--speed", type=float, default=1.0,
                   help="replay speed factor (default %(default)s)")
    p.add_argument("--loop", action="store_true", help="replay again and again until Ctrl-C")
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
    replay = None
    if args.replay:
        try:
            replay = Replay(load_capture(args.replay), speed=args.speed, loop=args.loop)
        except (CaptureError, ValueError) as err:
            print("mctrl-sim: {}".format(err), file=sys.stderr)
            return 2
    geometry = Geometry(wheel_diameter=args.wheel_diameter, gear_ratio=args.gear_ratio,
                        wheel_separation=args.wheel_separation)
    emu = emulator.Emulator(feedback_rate=args.rate, geometry=geometry,
                            length_byte=args.length_byte, link_path=args.link, replay=replay)
    done = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: done.set())
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    path = emu.start().path
    print(path, flush=True)
    print("mctrl-sim: controller emulated on {} (tty {}); Ctrl-C to stop".format(
        path, emu.slave_name), file=sys.stderr, flush=True)
    try:
        if replay is not None:
            play(emu, replay, done)
            return 0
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


def play(emu: emulator.Emulator, replay: Replay, done: threading.Event) -> None:
    """Start the replay at the host's first control frame; report when it ends."""
    print("mctrl-sim: replaying {} chunks at {:g}x{}; waiting for the host's first frame"
          .format(len(replay.chunks), replay.speed, ", looping" if replay.loop else ""),
          file=sys.stderr, flush=True)
    while not done.is_set() and not emu.received:
        done.wait(0.02)
    replay.start(time.monotonic())
    while not done.is_set() and not replay.done.wait(0.1):
        pass
    print("mctrl-sim: replay {} ({} chunks sent, {} round(s))".format(
        "finished" if replay.done.is_set() else "stopped", replay.sent, replay.rounds),
        file=sys.stderr)
    now = [r.command for r in list(emu.received)]
    print("mctrl-sim: " + compare(replay.host_commands, now), file=sys.stderr, flush=True)
