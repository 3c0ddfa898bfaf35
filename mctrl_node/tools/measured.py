"""What ``commission`` and ``calibrate`` share around their procedure: their options,
the settings in, the session on the port, the report out, the parameter file written,
and the exit status. No ROS here.
"""
from __future__ import annotations

import argparse
import sys
from typing import Callable, TextIO

from .cli import ToolError, settings_of
from .guard import SignalGuard
from .params_file import ParamsError, ParamsFile
from .report import Report, print_report, write_json
from .session import Aborted, Asker, Faulted, PortRefused, Session

#: The procedure of one tool: the session on the port, the questions, the findings.
Procedure = Callable[[Session, Asker, Report], None]
def measured_run(args: argparse.Namespace, out: TextIO, tool: str,
                 procedure: Procedure) -> int:
    """Settings in, the procedure on the port, the report out; the exit status. A
    ``--write`` file that cannot be written is refused before anything moves."""
    try:
        report = Report(tool, settings_of(args))
        if args.write:
            ParamsFile.read(args.write, args.config).where(args.node)
    except (ToolError, ParamsError) as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 2
    session = None
    try:
        with SignalGuard(raise_=Aborted):
            session = Session(args.port, args.baud,
                              feedback_timeout=report.settings.feedback_timeout)
            with session:
                procedure(session, Asker(sys.stdin, out), report)
    except (PortRefused, ToolError) as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 2
    except (Aborted, Faulted) as err:
        sent = session is not None and session.stop_sent
        print("mctrl-tool {}: stopped: {} ({})".format(
            tool, err, "stop frame sent" if sent else "STOP FRAME NOT SENT"), file=sys.stderr)
        return 1 if isinstance(err, Faulted) else 3
    print_report(report, out)
    return _written(args, report, tool, out)


def _written(args: argparse.Namespace, report: Report, tool: str, out: TextIO) -> int:
    """``--json`` and ``--write`` done; the run's status, 2 when one failed."""
    try:
        if args.json:
            write_json(args.json, report)
        if args.write and report.params:
            doc = ParamsFile.read(args.write, args.config)
            where = doc.where(args.node)
            doc.set(args.node, report.params, tool)
            doc.check(args.node, report.params)
            doc.save()
            print("{}: {} measured value(s) written to {} of {}".format(
                tool, len(report.params), where, args.write), file=out)
    except OSError as err:
        print("mctrl-tool: cannot write: {}".format(err), file=sys.stderr)
        return 2
    except ParamsError as err:
        print("mctrl-tool: {}; nothing was written".format(err), file=sys.stderr)
        return 2
    return report.status
