"""Start an executable's ``main`` with one clear line when its imports fail.

The scripts in ``scripts/`` are shims that call ``run``; a missing dependency (a
``python3`` that cannot see the system's packages, a workspace not sourced) is a user's
set-up problem, so it gets a sentence that says what to do, not a traceback.
"""
from __future__ import annotations

import importlib
import sys
from typing import NoReturn, Optional

HINTS = {
    "serial": "install python3-serial (apt) or pyserial (pip)",
    "rospy": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "rosgraph": "source your ROS setup.bash, and run with the system Python (/usr/bin/python3)",
    "dgvmsg": "build the workspace with dgvmsg in it and source its devel/setup.bash",
}


HELP = ("-h", "--help")


def run(command: str, module: str, usage: Optional[str] = None) -> NoReturn:
    """Import ``module`` and exit with its ``main()``'s status; given a ``usage``, a first
    argument -h or --help prints it before anything is imported (no ROS needed)."""
    if usage is not None and sys.argv[1:2] and sys.argv[1] in HELP:
        print(usage)
        sys.exit(0)
    try:
        main = importlib.import_module(module).main
    except ImportError as err:
        missing = (getattr(err, "name", None) or "").split(".")[0]
        hint = HINTS.get(missing, "check the installation")
        sys.exit("{}: cannot import {} with {} ({}): {}".format(
            command, missing or module, sys.executable, err, hint))
    sys.exit(main())
