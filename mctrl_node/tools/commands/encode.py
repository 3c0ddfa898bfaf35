"""``mctrl-tool encode``: the control frame for a speed."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ...core import protocol as p
from ..cli import rpm

HELP = "print the control frame for a speed"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    en = sub.add_parser("encode", help=HELP, description=HELP)
    en.add_argument("--rpm", nargs=2, type=rpm, required=True, metavar=("L", "R"))
    en.add_argument("--free", action="store_true", help="a side at 0 coasts instead of braking")
    en.add_argument("--no-bumpers", action="store_true", help="disable both bumper sensors")
    en.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    left, right = args.rpm
    idle = p.MOTOR_FREE if args.free else p.MOTOR_STOP
    frame = p.encode_command(left, right, left_state=p.motor_state_for(p.clamp_rpm(left), idle),
                             right_state=p.motor_state_for(p.clamp_rpm(right), idle),
                             front_bumper=not args.no_bumpers, rear_bumper=not args.no_bumpers)
    print(p.hexdump(frame), file=out)
    return 0
