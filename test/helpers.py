"""The base of the tests' helpers: where the repository is, which ROS this run is, and
waiting on conditions with timeouts. The others, by concern: ``processes`` (nodes and
demos started by a test), ``wire`` (the emulated line: injecting and reading),
``technician`` (mctrl-tool answered as a person would), ``ros_messages`` (commands and
messages of either generation). Fixtures are in ``conftest.py``."""
from __future__ import annotations

import importlib.util
import os
import sys
import time
from types import ModuleType
from typing import Callable

import pytest

#: The repository (through the links of a workspace's package folder, as run_tests sees it).
ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

#: The long ROS-free drives (the emulator driven in real time for a minute or more by a
#: tool, or the bench run end to end) run once per machine in CI: ``make test`` and the
#: Debian 13 leg run them, the Python 3.8 leg (MCTRL_LEG=py38) leaves them; the node's
#: tests, which run on that Python, it runs all.
LONG_ROS_FREE = pytest.mark.skipif(os.environ.get("MCTRL_LEG") == "py38",
                                   reason="a long ROS-free drive: make test runs it")


#: This run's ROS generation (one per run: test/conftest.py).
ROS2 = os.environ.get("ROS_VERSION") == "2"


def wait_until(predicate: Callable[[], object], timeout: float = 5.0,
               step: float = 0.01) -> bool:
    """Poll ``predicate`` until it holds or ``timeout`` passes."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step)
    return bool(predicate())


def holds_for(predicate: Callable[[], object], seconds: float, step: float = 0.01) -> bool:
    """Whether ``predicate`` holds at every poll for ``seconds``: "nothing happens for N
    s". False at the first poll it does not."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if not predicate():
            return False
        time.sleep(step)
    return bool(predicate())


def send_until(send: Callable[[], None], done: Callable[[], object], timeout: float = 5.0,
               period: float = 0.05) -> bool:
    """Call ``send()`` every ``period`` s, as a commander at a rate does, until ``done()``
    holds (True) or ``timeout`` passes (False)."""
    end = time.monotonic() + timeout
    while True:
        send()
        if done():
            return True
        if time.monotonic() >= end:
            return False
        time.sleep(period)   # pacing: the commander's rate


def settled(count: Callable[[], int], quiet: float = 0.3, timeout: float = 5.0) -> None:
    """Wait until ``count()`` has not changed for ``quiet`` s."""
    end = time.monotonic() + timeout
    last = count()
    while not holds_for(lambda: count() == last, quiet):
        assert time.monotonic() < end, "still changing after {} s".format(timeout)
        last = count()


def bench_module(name: str) -> ModuleType:
    """bench/NAME.py loaded by its path (bench/ is not a package), under its own name."""
    spec = importlib.util.spec_from_file_location(
        "bench_" + name, os.path.join(ROOT, "bench", name + ".py"))
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
