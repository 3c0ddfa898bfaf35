"""``mctrl-tool urdf``: the chassis model made from the parameters, or a URDF checked."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ...core.settings import Settings
from ..cli import ToolError, emit, settings_of

HELP = "print the chassis model (URDF) made from the parameters"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    ur = sub.add_parser("urdf", help=HELP, parents=[parameters],
                        description="Print the chassis model made from the node's parameters "
                        "(docs/description.md), or check a URDF's wheels against them.")
    ur.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    ur.add_argument("--frame-prefix", default="", metavar="PREFIX",
                    help="before every link name but base_frame's, e.g. robot1/")
    ur.add_argument("--ros2-control", action="store_true",
                    help="with the <ros2_control> block: the node as the hardware of "
                    "diff_drive_controller (docs/ros2.md, ros2_control)")
    ur.add_argument("--check", metavar="URDF",
                    help="say where this URDF's wheels differ from the parameters (exit 1)")
    ur.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """The model from the parameters; with --check, where a URDF disagrees with them."""
    from ...core import description
    settings = settings_of(args)
    if args.check is None:
        control = namespace_of(args.node) if args.ros2_control else None
        emit(args, out, description.urdf(settings, args.frame_prefix, control))
        return 0
    return check_urdf(args.check, settings, out)


def namespace_of(node: str) -> str:
    """``/robot1`` for the node ``/robot1/MCtrlNode`` (or ``robot1/MCtrlNode``)."""
    return "/" + node.strip("/").rpartition("/")[0]


def check_urdf(path: str, settings: Settings, out: TextIO) -> int:
    from ...core import description
    try:
        with open(path, encoding="utf-8") as f:
            lines = description.disagreements(f.read(), settings)
    except OSError as err:
        raise ToolError("cannot read {}: {}".format(path, err.strerror or err)) from None
    except description.ModelError as err:
        raise ToolError("{} {}".format(path, err)) from None
    for line in lines:
        print("{}: {}".format(path, line), file=out)
    if not lines:
        print("{}: its wheels agree with the parameters".format(path), file=out)
    return 1 if lines else 0
