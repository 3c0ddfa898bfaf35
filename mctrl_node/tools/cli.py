"""What every ``mctrl-tool`` subcommand shares: its error, the parent parsers of the
port and of the node's parameters, the argument types, and the settings read as the
node reads them. No ROS here.
"""
from __future__ import annotations

import argparse
from typing import Any, Callable, TextIO

from ..core import protocol as p
from ..core.settings import NODE_NAME, Settings, UsageError, make_settings
from .params_file import ParamsError, overrides, read_params

#: A subcommand: its arguments and the output, to the exit status.
Command = Callable[[argparse.Namespace, TextIO], int]


class ToolError(Exception):
    """A user mistake or an unusable port: printed as one line, exit status 1."""


def port_parent() -> argparse.ArgumentParser:
    """The serial port and its baud rate."""
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("port", help="serial port, e.g. /dev/ttyUSB0")
    ap.add_argument("--baud", type=int, default=p.BAUD_DEFAULT, help="default %(default)s")
    return ap


def parameters_parent() -> argparse.ArgumentParser:
    """The node's parameters: a parameter file, its section, ``NAME:=VALUE`` over it
    (anywhere on the line: ``mctrl_tool.parse_args``)."""
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("set", nargs="*", metavar="NAME:=VALUE",
                    help="a parameter over the file's, as the node's _NAME:=VALUE")
    ap.add_argument("-c", "--config", metavar="FILE",
                    help="the node's parameter file (config/mctrl.yaml or mctrl.ros2.yaml)")
    ap.add_argument("--node", default="/" + NODE_NAME, metavar="NAME",
                    help="the node's full name, whose sections of a ROS 2 file count, as "
                    "rcl matches them (%(default)s; /robot1/MCtrlNode in a namespace)")
    return ap


EPILOG = ("Exit 0: all agrees with the settings; 1: something differs; 2: a usage error or "
          "an unusable port; 3: stopped (stop frame sent).")


def measuring_parent() -> argparse.ArgumentParser:
    """The outputs and the consent of a measuring subcommand."""
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--json", metavar="FILE", help="write params, measured and problems")
    ap.add_argument("--write", metavar="FILE", help="set the measured values in this "
                    "parameter file (made from --config when it does not exist)")
    ap.add_argument("--report", metavar="FILE.html", help="write the commissioning report: "
                    "the values, the problems and the figures, one self-contained HTML file")
    ap.add_argument("--yes", action="store_true", help="do not ask before moving")
    return ap


def settings_of(args: argparse.Namespace) -> Settings:
    """The settings of --config's sections for --node, with NAME:=VALUE over them (the
    defaults for a subcommand that takes none)."""
    try:
        params = read_params(args.config, args.node) if getattr(args, "config", None) else {}
        params.update(overrides(getattr(args, "set", [])))
        return make_settings(params, {})
    except (ParamsError, UsageError) as err:
        raise ToolError(str(err)) from None


def above_zero(kind: Callable[[str], Any]) -> Callable[[str], Any]:
    """An argparse type: a number of ``kind`` > 0 (argparse says so and exits 2)."""
    def check(text: str) -> Any:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError("not a number: {!r}".format(text)) from None
        if not value > 0:
            raise argparse.ArgumentTypeError("must be > 0, got {!r}".format(text))
        return value
    return check


def rpm(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("RPM must be a whole number, got {!r}".format(text)) \
            from None


def write_text(path: str, text: str) -> None:
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as err:
        raise ToolError("cannot write {}: {}".format(path, err.strerror or err)) from None


def emit(args: argparse.Namespace, out: TextIO, text: str) -> None:
    """``text`` to ``-o``'s file, else to ``out``."""
    if args.output:
        write_text(args.output, text)
    else:
        out.write(text)
