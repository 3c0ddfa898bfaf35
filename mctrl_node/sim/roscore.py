"""A private roscore for the demo, the view, the bench and the tests: ``roscore -p PORT``
on 127.0.0.1 with a ROS_HOME of its own, stopped by its pid. No rospy here."""
from __future__ import annotations

import os
import signal
import subprocess
import tempfile
import time
import xmlrpc.client
from typing import Any, Dict, Optional

from .harness import free_port, stop_process


class RosCore:
    """``roscore -p PORT`` on 127.0.0.1 with its own ROS_HOME, stopped by its pid."""

    def __init__(self, port: Optional[int] = None, log_dir: Optional[str] = None) -> None:
        self.port = port or free_port()
        self.uri = "http://127.0.0.1:{}/".format(self.port)
        self.home = log_dir or tempfile.mkdtemp(prefix="mctrl-roscore-")
        self.proc: Optional["subprocess.Popen[bytes]"] = None

    def env(self, base: Optional[Dict[str, str]] = None) -> Dict[str, str]:
        """An environment whose ROS processes talk to this master on loopback only."""
        env = dict(os.environ if base is None else base)
        env.update(ROS_MASTER_URI=self.uri, ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1",
                   ROS_HOME=self.home)
        env.pop("ROS_IPV6", None)
        return env

    def start(self, timeout: float = 20.0) -> "RosCore":
        log = open(os.path.join(self.home, "roscore.out"), "wb")
        self.proc = subprocess.Popen(["roscore", "-p", str(self.port)], env=self.env(),
                                     stdout=log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True)
        log.close()
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError("roscore exited; see {}/roscore.out".format(self.home))
            if self.is_up():
                return self
            time.sleep(0.1)
        self.stop()
        raise RuntimeError("roscore did not come up in {:.0f} s".format(timeout))

    def is_up(self) -> bool:
        try:
            master: Any = xmlrpc.client.ServerProxy(self.uri)
            code, _, _ = master.getPid("/mctrl_harness")
        except (OSError, xmlrpc.client.Error):
            return False
        if code != 1:
            return False
        try:  # rosout registers after the master: wait for it too, /rosout is what nodes use
            code, _, topics = master.getSystemState("/mctrl_harness")
        except (OSError, xmlrpc.client.Error):
            return False
        return code == 1 and any(t[0] == "/rosout" for t in topics[1])

    def stop(self) -> None:
        if self.proc is not None:
            stop_process(self.proc, signal.SIGINT, timeout=10.0)
            self.proc = None

    def __enter__(self) -> "RosCore":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
