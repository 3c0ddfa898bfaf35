"""Fixtures of the ROS 2 node's tests: a private DDS domain on loopback, an rclpy client
spun on a thread of its own, and the node started as `ros2 run` starts it."""
from __future__ import annotations

import os
import random
import threading
from typing import Callable, Dict, Iterator, List, Optional

import pytest

from mctrl_node.sim import harness
from processes import NodeProcess


def run_domain() -> int:
    """A domain of this run's own (1-100): one drawn at random, and for pytest-xdist's
    workers (gw0, gw1, ...) consecutive ones after the run's, so no two of them meet."""
    uid = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    if not uid:
        return random.SystemRandom().randint(1, 100)
    return (int(uid, 16) + int(worker.lstrip("gw") or 0)) % 100 + 1


@pytest.fixture(scope="session", autouse=True)
def ros2_domain() -> Iterator[str]:
    """The run's domain, discovery on this machine only."""
    saved = dict(os.environ)
    domain = str(run_domain())
    os.environ.update(ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    yield domain
    os.environ.clear()
    os.environ.update(saved)


class Client:
    """This test process as an rclpy node, its executor on a thread (stopped at the end)."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.executors import MultiThreadedExecutor
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node("mctrl_test", context=self.context)
        self.executor = MultiThreadedExecutor(num_threads=2, context=self.context)
        self.executor.add_node(self.node)
        self._stopping = False
        self._thread = threading.Thread(target=self._spin, name="test-executor", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation as impl
        while not self._stopping and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.2)
            except impl.InvalidHandle:
                # a test destroyed a subscription while the wait set was being built (an
                # rclpy race of destroying from another thread): the next turn goes on
                continue

    def close(self) -> None:
        self._stopping = True
        self.executor.shutdown(timeout_sec=5.0)
        self.node.destroy_node()
        self.context.shutdown()
        self._thread.join(5.0)


@pytest.fixture(scope="session")
def rcl(ros2_domain) -> Iterator[Client]:
    client = Client()
    yield client
    client.close()


@pytest.fixture
def start_node2(ros2_domain, tmp_path) -> Iterator[Callable[..., NodeProcess]]:
    started: List[NodeProcess] = []

    def start(*args: str, env: Optional[Dict[str, str]] = None) -> NodeProcess:
        log = str(tmp_path / "node{}.log".format(len(started)))
        node = NodeProcess(harness.spawn(["MCtrlNode"] + list(args), env or dict(os.environ),
                                          log), log)
        started.append(node)
        return node

    yield start
    for node in started:
        node.stop()


@pytest.fixture
def participant(ros2_domain):
    """A node of a DDS participant of its own, for the publishers of one type on
    cmd_vel (the session's client may hold the other type there)."""
    import rclpy
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("mctrl_commander", context=ctx)
    yield node
    node.destroy_node()
    ctx.shutdown()
