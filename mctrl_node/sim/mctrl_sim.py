"""``mctrl-sim``: run the emulated controller until Ctrl-C (no ROS needed).

The chassis is the manual's unless a truth says otherwise (``--truth FILE``, ``--set
NAME=VALUE``, or the older single options): a "wrong" chassis to try the commissioning
and calibration tools on (docs/commissioning.md). ``--pose-topic`` publishes its true
pose as nav_msgs/Odometry on the ROS the environment names (a stand-in for motion
capture), for ``mctrl-tool calibrate --reference``.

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
from types import ModuleType
from typing import Any, Callable, List, Optional

from ..core.capture import CaptureError, load_capture
from . import emulator
from .replay import Replay, compare
from .truth import NAMES, Truth, TruthError, load_truth, make_truth


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="mctrl-sim",
        description="Emulated F407 motion controller on a pseudo-terminal. Prints the tty "
                    "to give the node, e.g. rosrun MCtrlNode MCtrlNode <tty> 115200 1 1")
    p.add_argument("--link", metavar="PATH",
                   help="also make PATH a symlink to the tty (stable across restarts)")
    p.add_argument("--truth", metavar="FILE",
                   help="the chassis as it really is: a YAML mapping of " + ", ".join(NAMES))
    p.add_argument("--set", dest="values", action="append", default=[],
                   metavar="NAME=VALUE", help="one truth value over the file's (YAML value)")
    p.add_argument("--rate", type=float, help="feedback frames per second (truth "
                   "feedback_rate, default {:g})".format(Truth().feedback_rate))
    p.add_argument("--gear-ratio", type=float, help="truth gear_ratio")
    p.add_argument("--wheel-diameter", type=float, help="truth wheel_diameter, m")
    p.add_argument("--wheel-separation", type=float, help="truth track, m")
    p.add_argument("--length-byte", type=lambda s: int(s, 0),
                   help="truth length_byte of feedback frames (default 0x{:02X})".format(
                       Truth().length_byte))
    p.add_argument("--pose-topic", metavar="TOPIC",
                   help="publish the true pose there as nav_msgs/Odometry (needs ROS 1 or 2)")
    p.add_argument("--status", action="store_true",
                   help="print the commanded and actual RPM once a second")
    p.add_argument("--replay", metavar="FILE",
                   help="play the controller side of a capture (mctrl-tool capture, or the "
                        "node's ~capture) with its timing, from the host's first frame on")
    p.add_argument("--speed", type=float, default=1.0,
                   help="replay speed factor (default %(default)s)")
    p.add_argument("--loop", action="store_true", help="replay again and again until Ctrl-C")
    return p


def main(argv: Optional[List[str]] = None,
         truth_pose: Optional[Callable[[], ModuleType]] = None) -> int:
    """``truth_pose``: the loader of a ROS generation's ``truth_pose`` module, for
    ``--pose-topic`` (handed in by scripts/mctrl-sim)."""
    argv = sys.argv[1:] if argv is None else argv
    # roslaunch appends __name:=... and __log:=...; they are not ours.
    args = build_parser().parse_args([a for a in argv if ":=" not in a])
    try:
        truth = truth_of(args)
    except TruthError as err:
        print("mctrl-sim: {}".format(err), file=sys.stderr)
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
    emu = emulator.Emulator(truth=truth, link_path=args.link, replay=replay)
    done = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: done.set())
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    path = emu.start().path
    print(path, flush=True)
    print("mctrl-sim: controller emulated on {} (tty {}); Ctrl-C to stop".format(
        path, emu.slave_name), file=sys.stderr, flush=True)
    pose = None if args.pose_topic is None else start_pose(args.pose_topic, emu, truth_pose)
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
        if pose is not None:
            pose.stop()
        emu.stop()
    return 0


#: The older single options, as truth names.
SINGLE = (("rate", "feedback_rate"), ("gear_ratio", "gear_ratio"),
          ("wheel_diameter", "wheel_diameter"), ("wheel_separation", "track"),
          ("length_byte", "length_byte"))


def truth_of(args: argparse.Namespace) -> Truth:
    """The file's truth, ``--set`` over it, the single options over both."""
    import yaml
    truth = load_truth(args.truth) if args.truth else Truth()
    values = {}
    for word in args.values:
        name, sep, value = word.partition("=")
        if not sep:
            raise TruthError("--set takes NAME=VALUE, got {!r}".format(word))
        values[name.strip()] = yaml.safe_load(value)
    for option, name in SINGLE:
        if getattr(args, option) is not None:
            values[name] = getattr(args, option)
    return make_truth(values, truth)


def start_pose(topic: str, emu: emulator.Emulator,
               truth_pose: Optional[Callable[[], ModuleType]]) -> Any:
    """The true pose publisher of the ROS the environment names (ROS_VERSION)."""
    if truth_pose is None:
        raise SystemExit("mctrl-sim: --pose-topic needs ROS: run scripts/mctrl-sim")
    return truth_pose().pose_publisher(topic, lambda: emu.firmware.pose).start()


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
