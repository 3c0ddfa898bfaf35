"""``mctrl-tool capture``: the controller's traffic recorded to a file (docs/capture.md)."""
from __future__ import annotations

import argparse
import time
from typing import Any, TextIO

from ..cli import ToolError, port_parent
from ..feed import LatestFeedback, fault_exit, open_link
from ..guard import SignalGuard

HELP = "record the controller's traffic to a file (docs/capture.md)"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    ca = sub.add_parser("capture", help=HELP, description=HELP, parents=[port_parent()])
    ca.add_argument("file", help="the capture file to write")
    ca.add_argument("--for", dest="seconds", type=float, help="stop after SECONDS")
    ca.add_argument("--max-mb", type=float, default=64.0,
                    help="size cap in MiB: recording stops there (default %(default)s)")
    ca.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """Record what the controller sends until a signal, --for or the size cap."""
    from ...core.capture import CaptureWriter
    try:
        writer = CaptureWriter(args.file, port=args.port, baud=args.baud,
                               max_bytes=int(args.max_mb * 1024 * 1024))
    except OSError as err:
        raise ToolError("cannot write {}: {}".format(args.file, err.strerror or err)) from None
    feed = LatestFeedback()
    try:
        link = open_link(args.port, args.baud, feed, tap=writer.record)
    except ToolError:
        writer.close()
        raise
    print("capturing {} to {} (the tool sends nothing); Ctrl-C stops".format(
        args.port, args.file), file=out, flush=True)
    end = None if args.seconds is None else time.monotonic() + args.seconds
    with SignalGuard() as guard:
        link.start()
        try:
            while not guard.event.wait(0.1) and not link.fault:
                if (end is not None and time.monotonic() >= end) or writer.capped:
                    break
        finally:
            link.close()
            writer.close()        # flushed and closed whole, whatever ended the run
    if link.fault:
        return fault_exit(link, "capture")
    print("captured {} feedback frames, {} bytes written{}".format(
        feed.count, writer.written, " (SIZE CAP REACHED)" if writer.capped else ""), file=out)
    return 0
