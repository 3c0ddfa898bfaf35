"""``mctrl-tool controllers``: the ros2_control controllers' file from the parameters."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ..cli import emit, settings_of


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    co = sub.add_parser("controllers", help="print the ros2_control controllers' parameter "
                        "file made from the parameters", parents=[parameters],
                        description="Print the parameter file of controller_manager, "
                        "diff_drive_controller and joint_state_broadcaster made from the "
                        "node's parameters (config/diff_drive.ros2.yaml is the defaults').")
    co.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    co.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """The ros2_control controllers' parameter file from the node's parameters."""
    from ...core import control
    emit(args, out, control.controllers_yaml(settings_of(args)))
    return 0
