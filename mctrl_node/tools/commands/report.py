"""``mctrl-tool report``: one commissioning report from the JSON of earlier runs."""
from __future__ import annotations

import argparse
import sys
from typing import Any, TextIO

HELP = "make a commissioning report (HTML) from commission and calibrate --json files"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    rp = sub.add_parser("report", help=HELP, description=HELP + ", one robot's runs in one "
                        "self-contained page (docs/commissioning.md). Exit 2: a file that is "
                        "not such a run, or runs of two robots; nothing is written then.")
    rp.add_argument("runs", nargs="+", metavar="JSON", help="--json files of commission or "
                    "calibrate, shown in this order")
    rp.add_argument("-o", "--output", default="report.html", help="the page (%(default)s)")
    rp.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..drawing import DrawingError
    from ..html_report import ReportError, write_report
    from ..report import RunFileError, read_run
    try:
        docs = [read_run(path) for path in args.runs]
        write_report(args.output, docs, args.runs)
    except (RunFileError, ReportError, DrawingError) as err:
        print("mctrl-tool report: {}; no report written".format(err), file=sys.stderr)
        return 2
    except OSError as err:
        print("mctrl-tool report: cannot write {}: {}".format(
            args.output, err.strerror or err), file=sys.stderr)
        return 2
    print("wrote {} ({} run{})".format(args.output, len(docs), "" if len(docs) == 1 else "s"),
          file=out)
    return 0
