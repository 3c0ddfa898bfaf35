"""Start an executable's ``main`` with one clear line when its imports fail.

The scripts in ``scripts/`` are shims that call ``run``; a missing dependency (a
``python3`` that cannot see the system's packages, a workspace not sourced) is a user's
set-up problem, so it gets a sentence that says what to do, not a traceback. A tool or
the emulator that can use ROS for one option (a pose topic) is handed the ROS side here,
from above: ``sim`` and ``tools`` never import ``ros`` or ``ros2`` themselves.
"""
from __future__ import annotations

import importlib
import os
import sys
import traceback
from types import ModuleType
from typing import Callable, Dict, NoReturn, Optional, Sequence

from . import imports

HINTS = {
    "serial": "install python3-serial (apt) or pyserial (pip)",
    "rospy": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "rosgraph": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "dgvmsg": "build the workspace with dgvmsg in it and source its devel/setup.bash",
}


HELP = ("-h", "--help")
#: This package: an error raised in it is its own bug (a traceback), wherever installed.
OWN_PACKAGE = __name__.split(".")[0]


def ros_side(name: str) -> Callable[[], ModuleType]:
    """A loader of ``mctrl_node.ros_io.NAME``, or ``mctrl_node.ros2_io.NAME`` when
    ROS_VERSION is 2: imported only when called, so the program runs without ROS until
    it is."""
    def load() -> ModuleType:
        generation = "ros2_io" if os.environ.get("ROS_VERSION") == "2" else "ros_io"
        return importlib.import_module("mctrl_node.{}.{}".format(generation, name))
    return load


def import_failure(err: BaseException, module: str) -> str:
    """What to say when importing ``module`` raised ``err``: the missing module and how
    to get it, or the installed one that does not load and why."""
    broken = failing_package(err)
    if isinstance(err, AttributeError) and broken in ("", OWN_PACKAGE):
        raise err   # our own code's mistake, not an installation's
    if imports.is_missing(err):
        missing = imports.top_name(err)
        return "cannot import {} with {} ({}): {}".format(
            missing or module, sys.executable, err, HINTS.get(missing, "check the installation"))
    broken = broken or module
    return "cannot import {} with {}: {}".format(
        module, sys.executable, imports.explain(err, broken, "check the installation"))


def failing_package(err: BaseException) -> str:
    """The top-level package of the installed file that raised ``err``, or ''."""
    for frame in reversed(traceback.extract_tb(err.__traceback__)):
        parts = frame.filename.replace(os.sep, "/").split("/")
        for marker in ("site-packages", "dist-packages"):
            if marker in parts[:-1]:
                rest = parts[parts.index(marker) + 1:]
                return rest[0].rsplit(".", 1)[0] if len(rest) == 1 else rest[0]
    return ""


def run(command: str, module: str, usage: Optional[str] = None,
        sides: Sequence[str] = (), block_exit_signals: bool = False) -> NoReturn:
    """Import ``module`` and exit with its ``main()``'s status; given a ``usage``, a first
    argument -h or --help prints it before anything is imported (no ROS needed). Each
    of ``sides`` is passed to ``main`` as a keyword: ``ros_side`` of that name. With
    ``block_exit_signals`` (a ``main`` that waits for them in ``sigwait``), they are
    blocked before the import, which may start threads (``common.signals``)."""
    if usage is not None and sys.argv[1:2] and sys.argv[1] in HELP:
        print(usage)
        sys.exit(0)
    if block_exit_signals:
        from .common import signals  # the standard library only: it cannot fail
        signals.block()
    try:
        main = importlib.import_module(module).main
    except (ImportError, AttributeError) as err:   # AttributeError: a binary mismatch
        sys.exit("{}: {}".format(command, import_failure(err, module)))
    loaders: Dict[str, Callable[[], ModuleType]] = {name: ros_side(name) for name in sides}
    sys.exit(main(**loaders))
