"""``mctrl-tool stop``: one braked stop frame."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ...core import protocol as p
from ..cli import port_parent
from ..feed import LatestFeedback, open_link

HELP = "send one stop frame (both sides braked)"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    s = sub.add_parser("stop", help=HELP, description=HELP, parents=[port_parent()])
    s.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    link = open_link(args.port, args.baud, LatestFeedback())
    sent = link.close(final=p.stop_frame())
    print("stop frame {}: {}".format("sent" if sent else "NOT sent", p.hexdump(p.stop_frame())),
          file=out)
    return 0 if sent else 1
