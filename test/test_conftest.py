"""The suite's own hygiene: a run ended by SIGTERM leaves no process it started."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys

from helpers import ROOT, wait_until

#: The suite's fixtures and the helper modules they import.
SUPPORT = ("conftest.py", "helpers.py", "processes.py", "wire.py", "technician.py",
           "ros_messages.py")

HOLD = '''
import os
import threading


def test_hold(roscore) -> None:
    with open(os.environ["PID_FILE"] + ".tmp", "w") as f:
        f.write(str(roscore.proc.pid))
    os.rename(os.environ["PID_FILE"] + ".tmp", os.environ["PID_FILE"])
    threading.Event().wait(120.0)
'''


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open("/proc/{}/stat".format(pid)) as f:     # a zombie is not running
        return f.read().rsplit(")", 1)[1].split()[0] != "Z"


def test_sigterm_tears_the_fixtures_down(tmp_path) -> None:
    for name in SUPPORT:
        shutil.copy(os.path.join(ROOT, "test", name), str(tmp_path / name))
    (tmp_path / "test_hold.py").write_text(HOLD)
    pid_file = tmp_path / "roscore.pid"
    env = dict(os.environ, PID_FILE=str(pid_file),
               PYTHONPATH=os.pathsep.join([ROOT, os.environ.get("PYTHONPATH", "")]))
    env.pop("PYTEST_ADDOPTS", None)                  # the outer run's selection, not ours
    run = subprocess.Popen([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                            str(tmp_path / "test_hold.py")], cwd=str(tmp_path), env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           start_new_session=True)
    core = 0
    try:
        assert wait_until(pid_file.exists, 60.0), "the roscore fixture did not start"
        core = int(pid_file.read_text())
        assert alive(core)
        run.send_signal(signal.SIGTERM)
        out = run.communicate(timeout=60)[0].decode(errors="replace")
        assert "KeyboardInterrupt" in out, out
        assert wait_until(lambda: not alive(core), 10.0), "roscore {} left running".format(core)
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
            run.wait()
        if core and alive(core):           # the failure under test: end what it left
            os.kill(core, signal.SIGINT)
            wait_until(lambda: not alive(core), 20.0)
