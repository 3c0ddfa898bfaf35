"""``mctrl-tool plot``: a recorded bag drawn into one PNG."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ..cli import ToolError

HELP = "draw a recorded bag: path, wheel speeds, battery (PNG, and an HTML page)"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    pl = sub.add_parser("plot", help=HELP, description=HELP)
    pl.add_argument("bag", help="a ROS 1 bag with odom, joint_states and battery")
    pl.add_argument("-o", "--output", default="run.png", help="PNG to write (%(default)s)")
    pl.add_argument("--odom", default="/odom", help="odometry topic (%(default)s)")
    pl.add_argument("--joints", default="/joint_states", help="joint states topic (%(default)s)")
    pl.add_argument("--battery", default="/battery", help="battery topic (%(default)s)")
    pl.add_argument("--html", metavar="FILE.html", help="also a self-contained page of the "
                    "same figure (SVG, its words as text), as the commissioning report's")
    pl.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..plot import PlotError, plot_bag
    try:
        summary = plot_bag(args.bag, args.output, odom=args.odom, joints=args.joints,
                           battery=args.battery, html=args.html)
    except PlotError as err:
        raise ToolError(str(err)) from None
    print("wrote {}{} ({})".format(args.output, " and " + args.html if args.html else "",
                                    summary), file=out)
    return 0
