"""What ``commission`` and ``calibrate`` found, and where it goes: the table on screen,
``--json FILE``; ``--write FILE`` is ``params_file``'s. No ROS here.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, TextIO

from ..core.settings import Settings
from .params_file import show

#: Relative difference under which a measured number agrees with the setting.
AGREES = 0.005
#: Exit statuses: all agree, something differs; 2 is a usage error, 3 a stopped run.
AGREE, DIFFER = 0, 1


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

    def found(self, name: str, value: Any, rel: float = AGREES) -> None:
        """A parameter measured: kept, and named as a difference when it is not the
        current setting (numbers within ``rel`` agree)."""
        self.params[name] = value
        self.differences[:] = [d for d in self.differences if not d.startswith(name + ":")]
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
        return {"tool": self.tool, "params": self.params, "measured": self.measured,
                "problems": self.problems, "differences": self.differences}


def print_report(report: Report, out: TextIO) -> None:
    """The table: each measured parameter beside its setting, then the problems."""
    print("", file=out)
    print("{:<32} {:>14} {:>14}".format("parameter", "measured", "set now"), file=out)
    for name, value in report.params.items():
        now = getattr(report.settings, name)
        mark = "" if not any(d.startswith(name + ":") for d in report.differences) else "  <-"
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
    with open(path, "w", encoding="utf-8") as f:
        json.dump(report.as_json(), f, indent=2, sort_keys=False)
        f.write("\n")
