"""What ``commission`` and ``calibrate`` found, and where it goes: the table on screen,
``--json FILE`` and ``--write FILE`` (a parameter file of either generation with the
measured values changed, each marked, the rest kept). No ROS here.
"""
from __future__ import annotations

import json
import os
import re
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, TextIO

from ..core.settings import Settings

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


def show(value: Any) -> str:
    """A value as YAML writes it (true, 0.5, [49])."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "{:.6g}".format(value)
    if isinstance(value, (list, tuple)):
        return "[{}]".format(", ".join(show(v) for v in value))
    return str(value)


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


def edited(text: str, params: Dict[str, Any], tool: str) -> str:
    """``text`` (a parameter file of either generation) with ``params`` set, each line
    marked as measured; a name the file lacks is added where its parameters are."""
    mark = "  # measured by mctrl-tool {} {}".format(tool, time.strftime("%Y-%m-%d"))
    lines = text.splitlines()
    ros2 = any(line.strip() == "ros__parameters:" for line in lines)
    for name, value in params.items():
        pattern = re.compile(r"^(\s*){}:(\s|$)".format(re.escape(name)))
        hits = [i for i, line in enumerate(lines) if pattern.match(line)]
        for i in hits:
            indent = lines[i][:len(lines[i]) - len(lines[i].lstrip())]
            lines[i] = "{}{}: {}{}".format(indent, name, show(value), mark)
        if not hits:
            at = insert_at(lines, ros2)
            lines.insert(at, "{}{}: {}{}".format(indent_of(lines, ros2), name, show(value),
                                                 mark))
    return "\n".join(lines) + "\n"


def insert_at(lines: List[str], ros2: bool) -> int:
    """Where a new parameter goes: after the first ros__parameters line, or the end."""
    if ros2:
        for i, line in enumerate(lines):
            if line.strip() == "ros__parameters:":
                return i + 1
    return len(lines)


def indent_of(lines: List[str], ros2: bool) -> str:
    if not ros2:
        return ""
    start = insert_at(lines, ros2)
    for line in lines[start:]:
        if line.strip() and not line.strip().startswith("#"):
            return line[:len(line) - len(line.lstrip())]
    return " " * 4


def new_file(ros2: bool) -> str:
    """A parameter file holding nothing yet, of the generation asked."""
    if ros2:
        return "# MCtrlNode parameters measured on this robot\n/**:\n  ros__parameters:\n"
    return "# MCtrlNode parameters measured on this robot\n"


def write_params(path: str, params: Dict[str, Any], tool: str,
                 template: Optional[str]) -> None:
    """``path`` (or, when it does not exist, ``template``'s text or a new file of the
    generation ROS_VERSION names) with ``params`` set."""
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            text = f.read()
    elif template is not None:
        with open(template, encoding="utf-8") as f:
            text = f.read()
    else:
        text = new_file(os.environ.get("ROS_VERSION") == "2")
    out = edited(text, params, tool)
    with open(path, "w", encoding="utf-8") as f:
        f.write(out)
