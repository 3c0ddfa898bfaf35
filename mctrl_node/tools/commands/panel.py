"""``mctrl-tool panel``: drive with keys and watch every field, in a terminal."""
from __future__ import annotations

import argparse
import sys
from typing import Any, TextIO

from ..cli import ToolError, port_parent, settings_of

HELP = "full-screen panel: drive with keys, watch every field"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    pa = sub.add_parser("panel", help=HELP, description=HELP + " (the node's parameters: "
                        "its directions, swap_sides and stall rule judge the wheels)",
                        parents=[port_parent(), parameters])
    pa.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """The full-screen panel; needs a terminal."""
    settings = settings_of(args)
    if not (sys.stdin.isatty() and out.isatty()):
        raise ToolError("panel needs a terminal (run it in a shell, not through a pipe)")
    from ..panel import run_panel
    return run_panel(args.port, args.baud, settings)
