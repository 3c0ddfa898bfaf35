"""``mctrl-tool commission``: a new chassis measured on blocks (docs/commissioning.md)."""
from __future__ import annotations

import argparse
from typing import Any, TextIO

from ..cli import EPILOG, above_zero, measuring_parent, port_parent

HELP = "measure a new chassis on blocks, wheels off the ground"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    cm = sub.add_parser("commission", help=HELP, parents=[port_parent(), parameters,
                                                          measuring_parent()],
                        description=HELP + " (docs/commissioning.md). " + EPILOG)
    cm.add_argument("--max-rpm", type=above_zero(int), default=300,
                    help="the fastest motor RPM any move uses (default %(default)s)")
    cm.add_argument("--no-look", action="store_true", help="do not ask which side turns "
                    "(left_dir, right_dir and swap_sides are then not measured)")
    cm.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """The automatic part, wheels off the ground."""
    from ..commission import Commission
    from ..measured import measured_run
    from ..report import Report
    from ..session import Asker, Session

    def procedure(session: Session, asker: Asker, report: Report) -> None:
        Commission(session, asker, report, args.max_rpm, look=not args.no_look).run(args.yes)
    return measured_run(args, out, "commission", procedure)
