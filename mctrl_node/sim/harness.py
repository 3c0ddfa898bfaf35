"""A private roscore on a free loopback port, and helpers to run ROS processes by pid.

Used by ``make demo``/``make sim`` and the tests. Nothing here touches a process it did
not start, and nothing listens off 127.0.0.1.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import tempfile
import time
import xmlrpc.client
from typing import Any, Dict, List, Optional


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def stop_process(proc: "subprocess.Popen[bytes]", sig: int = signal.SIGINT,
                 timeout: float = 10.0) -> Optional[int]:
    """Signal ``proc``'s process group (it was started with start_new_session), wait,
    then SIGKILL it if it does not go. Returns the exit status."""
    if proc.poll() is not None:
        return proc.returncode
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass
    try:
        return proc.wait(timeout)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        return proc.wait(5)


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


def spawn(cmd: List[str], env: Dict[str, str], log_path: str) -> "subprocess.Popen[bytes]":
    """Start ``cmd`` in its own session (so it can be signalled as a group), output to a log."""
    log = open(log_path, "wb")
    try:
        return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
    finally:
        log.close()
