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
from types import ModuleType
from typing import Callable, Dict, NoReturn, Optional, Sequence

HINTS = {
    "serial": "install python3-serial (apt) or pyserial (pip)",
    "rospy": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "rosgraph": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "dgvmsg": "build the workspace with dgvmsg in it and source its devel/setup.bash",
}


HELP = ("-h", "--help")


def ros_side(name: str) -> Callable[[], ModuleType]:
    """A loader of ``mctrl_node.ros_io.NAME``, or ``mctrl_node.ros2_io.NAME`` when
    ROS_VERSION is 2: imported only when called, so the program runs without ROS until
    it is."""
    def load() -> ModuleType:
        generation = "ros2_io" if os.environ.get("ROS_VERSION") == "2" else "ros_io"
        return importlib.import_module("mctrl_node.{}.{}".format(generation, name))
    return load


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
    except ImportError as err:
        missing = (getattr(err, "name", None) or "").split(".")[0]
        hint = HINTS.get(missing, "check the installation")
        sys.exit("{}: cannot import {} with {} ({}): {}".format(
            command, missing or module, sys.executable, err, hint))
    loaders: Dict[str, Callable[[], ModuleType]] = {name: ros_side(name) for name in sides}
    sys.exit(main(**loaders))
