"""``make view``: the emulated chassis driving in RViz, before the real one arrives.

A private roscore on a free loopback port, then ``roslaunch MCtrlNode view.launch`` in
this terminal (the emulator, the node, robot_state_publisher, the tour and RViz) until
RViz is closed or Ctrl-C; then the roscore goes too. Needs a display and RViz.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
from typing import List, Optional

from .roscore import RosCore


def problem() -> Optional[str]:
    """Why this cannot show anything here, or None."""
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        return ("view: no display (DISPLAY is not set). Run it in a desktop session or with "
                "ssh -X; `make test` checks the same view headless.")
    if shutil.which("rviz") is None:
        return "view: RViz is not installed (Debian: apt-get install rviz; Noetic: ros-noetic-rviz)"
    return None


def main(argv: Optional[List[str]] = None) -> int:
    why = problem()
    if why:
        print(why, file=sys.stderr)
        return 2
    core = RosCore(log_dir=tempfile.mkdtemp(prefix="mctrl-view-"))
    print("view: starting roscore on {}".format(core.uri), flush=True)
    core.start()
    link = os.path.join(core.home, "ttyMCTRL")
    cmd = ["roslaunch", "MCtrlNode", "view.launch", "link:=" + link] + list(
        sys.argv[1:] if argv is None else argv)
    print("view: {} (close RViz or press Ctrl-C to stop)".format(" ".join(cmd)), flush=True)
    try:
        proc = subprocess.Popen(cmd, env=core.env())
        # roslaunch shares this terminal and takes the Ctrl-C itself (it started with
        # SIGINT as we had it): we wait for it to finish, then stop the roscore
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, lambda *_: proc.send_signal(signal.SIGINT))
        return proc.wait()
    finally:
        core.stop()


if __name__ == "__main__":
    sys.exit(main())
