"""``mctrl-tool``: the Linux replacement for the vendor's Windows serial test tool.

No ROS needed. ``monitor`` shows the decoded feedback live, ``drive`` sends a speed every
100 ms and stops at the end or on Ctrl-C, ``stop`` sends one stop frame, ``decode``
explains a frame field by field, ``encode`` prints a control frame, and ``plot`` draws
a recorded bag (path, wheel speeds, battery) into one PNG; ``urdf`` prints the chassis
model from a parameter file (or checks a URDF against one), ``controllers`` the
ros2_control controllers' parameter file; ``commission`` (on blocks) and ``calibrate``
(on the floor) measure what the manual leaves open (docs/commissioning.md), and
``report`` makes their HTML report from their JSON files. Each subcommand is a module
of ``tools.commands``.
"""
from __future__ import annotations

import argparse
import sys
from types import ModuleType
from typing import Callable, List, Optional

from ..common.parameters import assignment
from .cli import ToolError, parameters_parent
from .commands import COMMANDS


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="mctrl-tool", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    parameters = parameters_parent()
    for command in COMMANDS:
        command.register(sub, parameters)
    return ap


def parse_args(argv: Optional[List[str]]) -> argparse.Namespace:
    """The command line; ``NAME:=VALUE`` may stand anywhere after the subcommand, as
    rosrun takes ``_NAME:=VALUE`` (argparse alone stops taking positionals at an
    option)."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    words = [w for w in extra if assignment(w) is not None]
    if hasattr(args, "set") and len(words) == len(extra):
        args.set += words
    elif extra:
        parser.parse_args(argv)         # argparse's own words for what it does not know
    return args


def main(argv: Optional[List[str]] = None,
         reference: Optional[Callable[[], ModuleType]] = None) -> int:
    """``reference``: the loader of a ROS generation's ``reference`` module, for
    ``calibrate --reference`` (handed in by scripts/mctrl-tool)."""
    args = parse_args(argv)
    args.reference_side = reference
    args.argv = list(sys.argv[1:] if argv is None else argv)    # for the reports' record
    try:
        return int(args.fn(args, sys.stdout))
    except ToolError as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 1
