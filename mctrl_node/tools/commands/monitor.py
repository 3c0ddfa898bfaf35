"""``mctrl-tool monitor``: the decoded feedback live, with frames/s and error counts."""
from __future__ import annotations

import argparse
import time
from typing import Any, TextIO

from ..cli import port_parent, settings_of
from ..feed import LatestFeedback, fault_exit, open_link, status_line
from ..guard import SignalGuard

HELP = "show decoded feedback live, with frames/s and error counts"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    m = sub.add_parser("monitor", help=HELP, description=HELP,
                       parents=[port_parent(), parameters])
    m.add_argument("--for", dest="seconds", type=float, help="stop after SECONDS")
    m.add_argument("--count", type=int, help="stop after COUNT frames")
    m.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    settings = settings_of(args)
    feed = LatestFeedback()
    link = open_link(args.port, args.baud, feed)
    tty = out.isatty()
    end = None if args.seconds is None else time.monotonic() + args.seconds
    with SignalGuard() as guard:
        link.start()
        try:
            while not guard.event.is_set() and not link.fault:
                if end is not None and time.monotonic() >= end:
                    break
                if args.count is not None and feed.count >= args.count:
                    break
                guard.event.wait(0.25 if tty else 1.0)
                line = status_line(feed, link, settings)
                out.write(("\r\x1b[K" + line) if tty else line + "\n")
                out.flush()
        finally:
            link.close()
            if tty:
                out.write("\n")
    return fault_exit(link, "monitor") or (0 if feed.count else 1)
