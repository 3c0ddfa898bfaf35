"""Shared fixtures: a private roscore, a rospy client, the emulator, the node under test.

Helper functions are in ``helpers.py``; no test module imports another.
"""
from __future__ import annotations

import os
import signal
import xmlrpc.client
from typing import Callable, Dict, Iterator, List, Optional

import pytest

from helpers import ROOT  # noqa: F401  (ROOT: the repository on sys.path)
from mctrl_node.sim import emulator, harness
from mctrl_node.sim.roscore import RosCore
from processes import NodeProcess

#: One ROS generation per run: `make test` (ROS 1) leaves test/ros2 to `make test-ros2`,
#: which runs test/ros2 and the ROS-free folders in the ROS 2 venv (dev/ros2env).
ROS2 = os.environ.get("ROS_VERSION") == "2"
collect_ignore = ["ros", "bench", "test_package.py", "test_conftest.py"] \
    if ROS2 else ["ros2"]


def pytest_configure(config: pytest.Config) -> None:
    """A SIGTERM (a CI job's timeout, a `kill`) ends the run as Ctrl-C does, so every
    fixture's teardown runs and no roscore, node or emulator is left running."""
    signal.signal(signal.SIGTERM, _interrupt)


def _interrupt(signum: int, _frame: object) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_DFL)       # a second one ends it at once
    raise KeyboardInterrupt("signal {}".format(signum))


@pytest.fixture(scope="session")
def roscore(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RosCore]:
    core = RosCore(log_dir=str(tmp_path_factory.mktemp("roscore")))
    core.start()
    saved = dict(os.environ)
    os.environ.update(core.env())
    yield core
    core.stop()
    os.environ.clear()
    os.environ.update(saved)


@pytest.fixture(scope="session")
def rosclient(roscore: RosCore):
    """This test process as a rospy node (one per process, so session-wide)."""
    import rospy
    rospy.init_node("mctrl_test", anonymous=True, disable_signals=True)
    return rospy


@pytest.fixture
def emu(tmp_path) -> Iterator[emulator.Emulator]:
    e = emulator.Emulator(link_path=str(tmp_path / "ttyMCTRL"))
    e.start()
    yield e
    e.stop()


@pytest.fixture
def start_node(roscore: RosCore, tmp_path) -> Iterator[Callable[..., NodeProcess]]:
    started: List[NodeProcess] = []

    def start(*args: str, env: Optional[Dict[str, str]] = None) -> NodeProcess:
        # `_param:=value` arguments persist on the parameter server: start each node clean.
        xmlrpc.client.ServerProxy(roscore.uri).deleteParam("/mctrl_test", "/MCtrlNode")
        log = str(tmp_path / "node{}.log".format(len(started)))
        cmd = ["rosrun", "MCtrlNode", "MCtrlNode"] + list(args)
        node = NodeProcess(harness.spawn(cmd, env or roscore.env(), log), log)
        started.append(node)
        return node

    yield start
    for node in started:
        node.stop()


@pytest.fixture(scope="module")
def ctrl(rosclient):
    """A /CtrlCmd publisher of this test process."""
    from dgvmsg.msg import DriverVelocity
    return rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=10, tcp_nodelay=True)


@pytest.fixture(scope="module")
def cmd_vel(rosclient):
    """A /cmd_vel publisher of this test process."""
    from geometry_msgs.msg import Twist
    return rosclient.Publisher("/cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
