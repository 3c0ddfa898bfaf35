"""What ``commission`` and ``calibrate`` share around their procedure: their options,
the settings in, the session on the port, the report out, the parameter file written,
and the exit status. No ROS here.
"""
from __future__ import annotations

import argparse
import datetime
import os
import sys
from typing import Callable, TextIO

from ..version import VERSION
from .cli import ToolError, settings_of
from .drawing import DrawingError, pyplot
from .guard import SignalGuard
from .html_report import write_report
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
        record(args, report)
        if args.report:
            writable(args.report)
            pyplot()
    except (ToolError, ParamsError, DrawingError) as err:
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


def record(args: argparse.Namespace, report: Report) -> None:
    """Where and when the run is made, and the settings file's notes, for the report."""
    report.meta.update(
        date=datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        version=VERSION, port=args.port, settings_file=args.config, node=args.node,
        command=["mctrl-tool"] + list(getattr(args, "argv", [])))
    if args.config:
        report.notes.update(ParamsFile.read(args.config).notes(args.node))


def writable(path: str) -> None:
    """A file can be made at ``path`` (checked before anything moves)."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path) or not os.access(folder, os.W_OK):
        raise ToolError("cannot write {}: {}".format(
            path, "it is a folder" if os.path.isdir(path) else "no such folder, or no "
            "permission to write in it"))


def _written(args: argparse.Namespace, report: Report, tool: str, out: TextIO) -> int:
    """``--json``, ``--report`` and ``--write`` done; the run's status, 2 when one failed."""
    try:
        if args.json:
            write_json(args.json, report)
        if args.report:
            write_report(args.report, [report.as_json()])
            print("{}: report written to {}".format(tool, args.report), file=out)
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
    except DrawingError as err:
        print("mctrl-tool: cannot draw the report: {}".format(err), file=sys.stderr)
        return 2
    return report.status
