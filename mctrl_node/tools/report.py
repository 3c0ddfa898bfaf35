"""What ``commission`` and ``calibrate`` found, and where it goes: the table on screen,
``--json FILE`` (read back by ``read_run``, for ``mctrl-tool report``); ``--write FILE``
is ``params_file``'s, ``--report FILE`` is ``html_report``'s. No ROS here.

The JSON holds what the report draws (``data``: each step's samples, each run's end
points) and what it says (``meta``: when, which tool and version, the port, the
settings file and node), so a report made from it later is the one made at the robot.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, TextIO

from ..core.settings import Settings
from .atomic import write_beside
from .params_file import show

#: What the JSON says it is, and the version of its layout this mctrl-tool writes and
#: reads (files of mctrl-tool 1.5.0 and older carry neither).
FORMAT = "mctrl-tool run"
FORMAT_VERSION = 1
TOOLS = ("commission", "calibrate")

#: ``measured[name + INTERVAL]``: the 95 % interval (low, high) of parameter ``name``.
INTERVAL = "_95"
#: Relative difference under which a measured number agrees with the setting.
AGREES = 0.005
#: Exit statuses: all agree, something differs; 2 is a usage error, 3 a stopped run.
AGREE, DIFFER = 0, 1


def names(difference: str, name: str) -> bool:
    """Whether a difference (``name: measured X, set Y``) is of parameter ``name``."""
    return difference.startswith(name + ":")


def differs(differences: List[str], name: str) -> bool:
    """Whether ``name``'s measured value differs from its setting."""
    return any(names(d, name) for d in differences)


def interval_text(low: Optional[float], high: Optional[float]) -> str:
    """A 95 % interval as the tools say it: None below is 0, None above unbounded."""
    return "{} to {}".format("0" if low is None else "{:.3g}".format(low),
                             "unbounded" if high is None else "{:.3g}".format(high))


@dataclass
class Report:
    """One run's findings: ``params`` under the node's names (only what was measured),
    ``measured`` (the raw figures), ``problems`` (what to change at the robot), and
    ``differences`` (each measured parameter that is not the current setting)."""

    tool: str
    settings: Settings
    params: Dict[str, Any] = field(default_factory=dict)
    measured: Dict[str, Any] = field(default_factory=dict)
    problems: List[str] = field(default_factory=list)
    differences: List[str] = field(default_factory=list)
    #: What the figures draw, by figure (``html_report``), and where the run was made.
    data: Dict[str, Any] = field(default_factory=dict)
    meta: Dict[str, Any] = field(default_factory=dict)
    #: The settings file's comment beside each setting (``ParamsFile.notes``).
    notes: Dict[str, str] = field(default_factory=dict)

    def found(self, name: str, value: Any, rel: float = AGREES) -> None:
        """A parameter measured: kept, and named as a difference when it is not the
        current setting (numbers within ``rel`` agree)."""
        self.params[name] = value
        self.differences[:] = [d for d in self.differences if not names(d, name)]
        now = getattr(self.settings, name)
        if isinstance(value, float) and not isinstance(now, bool):
            same = abs(value - float(now)) <= rel * max(abs(float(now)), 1e-9)
        else:
            same = value == (list(now) if isinstance(now, tuple) else now)
        if not same:
            self.differences.append("{}: measured {}, set {}".format(
                name, show(value), show(now)))

    def problem(self, text: str) -> None:
        self.problems.append(text)

    @property
    def status(self) -> int:
        return DIFFER if self.differences or self.problems else AGREE

    def as_json(self) -> Dict[str, Any]:
        """The run as its JSON file holds it (tuples as lists, as read back)."""
        doc = {"format": FORMAT, "format_version": FORMAT_VERSION, "tool": self.tool,
               "meta": self.meta, "settings": dataclasses.asdict(self.settings),
               "notes": self.notes, "params": self.params, "measured": self.measured,
               "problems": self.problems, "differences": self.differences,
               "data": self.data}
        return json.loads(json.dumps(doc))


def print_report(report: Report, out: TextIO) -> None:
    """The table: each measured parameter beside its setting, then the problems."""
    print("", file=out)
    print("{:<32} {:>14} {:>14}".format("parameter", "measured", "set now"), file=out)
    for name, value in report.params.items():
        now = getattr(report.settings, name)
        mark = "  <-" if differs(report.differences, name) else ""
        print("{:<32} {:>14} {:>14}{}".format(name, show(value), show(now), mark), file=out)
    for name, value in report.measured.items():
        print("{:<32} {}".format(name, json.dumps(value)), file=out)
    for text in report.problems:
        print("PROBLEM: " + text, file=out)
    verdict = ("everything agrees with the current settings" if report.status == AGREE
               else "{} difference(s), {} problem(s)".format(len(report.differences),
                                                            len(report.problems)))
    print("{}: {}".format(report.tool, verdict), file=out)


def write_json(path: str, report: Report) -> None:
    write_beside(path, json.dumps(report.as_json(), indent=2, sort_keys=False) + "\n")


class RunFileError(Exception):
    """A file that is not a run of these tools in this format: says what it is."""


#: The keys of a run and the type of each (``read_run`` checks them).
SHAPE = {"tool": str, "meta": dict, "settings": dict, "notes": dict, "params": dict,
         "measured": dict, "problems": list, "differences": list, "data": dict}


def read_run(path: str) -> Dict[str, Any]:
    """A run's JSON file as ``Report.as_json`` wrote it; RunFileError naming what else
    it is (unreadable, not JSON, not ours, another format version, damaged)."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as err:
        raise RunFileError("cannot read {}: {}".format(path, err.strerror or err)) from err
    except ValueError as err:         # JSONDecodeError and bad UTF-8 alike
        raise RunFileError("{}: not a JSON file ({})".format(path, err)) from err
    return checked_run(doc, path)


def checked_run(doc: Any, path: str) -> Dict[str, Any]:
    """``doc`` if it is a run of this format version, else RunFileError."""
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        if isinstance(doc, dict) and doc.get("tool") in TOOLS and "params" in doc:
            raise RunFileError("{}: written by an mctrl-tool {} older than format versions "
                               "(1.5.0 or before), which kept no samples to draw: run it "
                               "again".format(path, doc["tool"]))
        raise RunFileError("{}: not a file of mctrl-tool commission or calibrate (their "
                           "--json files say \"format\": \"{}\")".format(path, FORMAT))
    version = doc.get("format_version")
    if version != FORMAT_VERSION:
        newer = isinstance(version, int) and version > FORMAT_VERSION
        raise RunFileError("{}: format version {}, and this mctrl-tool reads version {}: "
                           "make the report with {}".format(
                               path, json.dumps(version), FORMAT_VERSION,
                               "the newer mctrl-tool that wrote it" if newer else
                               "the mctrl-tool that wrote it"))
    bad = [key for key, kind in SHAPE.items() if not isinstance(doc.get(key), kind)]
    if bad or doc["tool"] not in TOOLS:
        raise RunFileError("{}: damaged: {} missing or of the wrong type".format(
            path, ", ".join(bad) or "tool"))
    return doc
