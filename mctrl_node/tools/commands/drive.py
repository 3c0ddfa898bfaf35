"""``mctrl-tool drive``: a raw speed every 100 ms, stopped at the end and on a signal."""
from __future__ import annotations

import argparse
import time
from typing import Any, TextIO

from ...core import chassis
from ...core import protocol as p
from ..cli import port_parent, rpm, settings_of
from ..feed import LatestFeedback, fault_exit, open_link, status_line
from ..guard import SignalGuard

#: How often ``drive`` repeats its frame: the keepalive the manual recommends, s.
PERIOD = 1.0 / chassis.KEEPALIVE_RATE
HELP = "send a speed every 100 ms; stop at the end and on Ctrl-C"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    d = sub.add_parser("drive", help=HELP, description=HELP,
                       parents=[port_parent(), parameters])
    d.add_argument("--rpm", nargs=2, type=rpm, required=True, metavar=("L", "R"),
                   help="motor RPM of address 100 and 101, raw (-3500..3500)")
    d.add_argument("--for", dest="seconds", type=float, help="drive for SECONDS, then stop")
    d.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    settings = settings_of(args)
    left, right = args.rpm
    frame = p.encode_command(left, right)
    feed = LatestFeedback()
    link = open_link(args.port, args.baud, feed)
    print("driving: left {:+d} right {:+d} RPM every {:.0f} ms{}; Ctrl-C stops".format(
        p.clamp_rpm(left), p.clamp_rpm(right), PERIOD * 1000,
        "" if args.seconds is None else " for {:g} s".format(args.seconds)), file=out)
    end = None if args.seconds is None else time.monotonic() + args.seconds
    with SignalGuard() as guard:
        link.start()
        next_t = time.monotonic()
        try:
            while not guard.event.is_set() and not link.fault and \
                    (end is None or time.monotonic() < end):
                link.write(frame)
                next_t += PERIOD
                guard.event.wait(max(0.0, next_t - time.monotonic()))
        finally:
            sent = link.close(final=p.stop_frame())
    if link.fault:
        return fault_exit(link, "drive")
    print("stopped ({})".format("stop frame sent" if sent else "STOP FRAME NOT SENT"), file=out)
    print(status_line(feed, link, settings), file=out)
    return 0 if sent else 1
