"""A private roscore on a free loopback port, and helpers to run ROS processes by pid.

Used by ``make demo``/``make sim`` and the tests. Nothing here touches a process it did
not start, and nothing listens off 127.0.0.1.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
from typing import Dict, List, Optional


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


def spawn(cmd: List[str], env: Dict[str, str], log_path: str) -> "subprocess.Popen[bytes]":
    """Start ``cmd`` in its own session (so it can be signalled as a group), output to a log."""
    log = open(log_path, "wb")
    try:
        return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
    finally:
        log.close()
