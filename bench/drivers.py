"""The drivers the benchmark runs side by side, and what it reads off their processes.

``node`` is MCtrlNode with every feature on; ``floor`` is bench/rospy_floor.py, the lean rospy
driver; ``twin`` is bench/roscpp_floor.cpp, the same in roscpp; ``relay`` is
bench/rospy_relay.py, a command's frame written and nothing else; on ROS 2, the rclpy node and
bench/rclpy_floor.py, and ``managed``, the ROS 2 node as a lifecycle node (activated).
Each has its own emulated port and namespace. On ROS 2 all subscribe to the one global
/CtrlCmd, so a single publish reaches every driver in the same instant (paired samples);
on ROS 1 each has its own CtrlCmd, published to in turn (rospy writes to subscribers one
after another: bench/ros1_bench.py ``Side``).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from typing import Callable, Dict, List, Optional, Tuple

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from mctrl_node.core import chassis  # noqa: E402
from mctrl_node.sim import emulator, harness  # noqa: E402

TWIN_SOURCE = os.path.join(ROOT, "bench", "roscpp_floor.cpp")


def build_twin(out_dir: str) -> Tuple[Optional[str], str]:
    """Compile the C++ twin; (path, "") or (None, the one-line reason it cannot be)."""
    gxx = shutil.which("g++")
    if gxx is None:
        return None, "no C++ compiler (apt-get install g++)"
    if shutil.which("pkg-config") is None:
        return None, "no pkg-config to find roscpp with (apt-get install pkg-config)"
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "roscpp"], capture_output=True,
                           text=True)
    prefixes = [p for p in os.environ.get("CMAKE_PREFIX_PATH", "").split(":") if p]
    headers = ["/usr/include/ros/ros.h"] + [os.path.join(p, "include", "ros", "ros.h")
                                            for p in prefixes]
    if flags.returncode != 0 or not any(os.path.exists(h) for h in headers):
        return None, "no roscpp headers (Debian: apt-get install libroscpp-dev)"
    include = [os.path.join(p, "include") for p in prefixes
               if os.path.isdir(os.path.join(p, "include", "dgvmsg"))]
    if not include:
        return None, "no generated dgvmsg headers (build the workspace: make setup)"
    binary = os.path.join(out_dir, "twin")
    cmd = [gxx, "-O2", "-std=c++14", TWIN_SOURCE, "-o", binary, "-lpthread"] + \
        ["-I" + i for i in include] + flags.stdout.split()
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        lines = res.stderr.strip().splitlines() or ["(no message)"]
        first_error = next((ln for ln in lines if "error" in ln), lines[-1])
        return None, "the twin does not compile: " + first_error.strip()
    return binary, ""


#: Another clone of this repository (a git worktree of an earlier commit), whose node runs
#: beside this one as driver "base" under the same load: what a change costs, paired.
BASELINE = os.environ.get("MCTRL_BENCH_BASELINE", "")


def with_baseline(names: List[str]) -> List[str]:
    """The drivers' names, "base" added when MCTRL_BENCH_BASELINE names a clone."""
    return names + (["base"] if BASELINE else [])


def baseline_node(tty: str) -> List[str]:
    """The baseline clone's node, started from its scripts/ as a clone runs it."""
    return [sys.executable, os.path.join(BASELINE, "scripts", "MCtrlNode"), tty, "115200",
            "1", "1"]


def byte_compile() -> List[str]:
    """Byte-compile every driver's Python, as an installed package is (setup.py install,
    a Debian package) and as a clone's first run leaves it: the bench's environment
    writes no byte code (dev/rosenv), and without it each start of the node compiled its
    modules again, about 25 ms that no user's node spends (docs/performance.md, "The
    floors that do the same work"). The trees compiled."""
    import compileall
    import importlib.util
    trees = [os.path.join(ROOT, "mctrl_node"), os.path.join(ROOT, "bench")]
    if BASELINE:
        trees.append(os.path.join(BASELINE, "mctrl_node"))
    spec = importlib.util.find_spec("dgvmsg")            # the generated messages
    if spec is not None:
        trees.extend(spec.submodule_search_locations or [])
    for tree in trees:
        compileall.compile_dir(tree, quiet=1)
    return trees


def ros1_command(name: str, twin: Optional[str] = None) -> Callable[[str], List[str]]:
    """The ROS 1 drivers, each in namespace ``/<name>`` (its CtrlCmd ``/<name>/CtrlCmd``:
    the bench publishes to each in turn)."""
    remap = ["__ns:=/" + name]

    def command(tty: str) -> List[str]:
        if name == "node":
            return ["rosrun", "MCtrlNode", "MCtrlNode", tty, "115200", "1", "1"] + remap
        if name == "base":
            return baseline_node(tty) + remap
        if name in ("floor", "relay"):
            script = "rospy_floor.py" if name == "floor" else "rospy_relay.py"
            return [sys.executable, os.path.join(ROOT, "bench", script), tty] + remap
        assert twin is not None
        return [twin, tty, repr(chassis.MM_PER_COUNT), repr(chassis.WHEEL_SEPARATION)] + remap
    return command


def ros2_command(name: str) -> Callable[[str], List[str]]:
    """The ROS 2 node (``MCtrlNode`` on PATH, as ros2 run starts it) or the rclpy floor."""
    remap = ["--ros-args", "-r", "__ns:=/" + name, "-r", "CtrlCmd:=/CtrlCmd"]

    def command(tty: str) -> List[str]:
        if name == "node":
            return ["MCtrlNode", tty, "115200", "1", "1"] + remap
        if name == "managed":
            return ["MCtrlNode", tty, "115200", "1", "1"] + remap + ["-p", "managed:=true"]
        if name == "base":
            return baseline_node(tty) + remap
        return [sys.executable, os.path.join(ROOT, "bench", "rclpy_floor.py"), tty] + remap
    return command


#: The drivers that read nothing and publish no feedback: the bench writes none to them
#: (a port nobody reads fills, and the write that blocks would hold up every driver's).
FEEDBACKLESS = ("relay",)


class Driver:
    """One driver process on its own emulated port, started with ``command(tty)``."""

    def __init__(self, name: str, command: Callable[[str], List[str]], env: Dict[str, str],
                 workdir: str) -> None:
        self.name = name
        self.feedback = name not in FEEDBACKLESS
        self.emu = emulator.Emulator(history=400000).start()
        self.emu.faults.silent = True           # the benchmark writes the feedback itself
        self.proc = harness.spawn(command(self.emu.path), env,
                                  os.path.join(workdir, name + ".log"))

    @property
    def pid(self) -> int:
        return self.proc.pid

    def stop(self) -> None:
        harness.stop_process(self.proc, timeout=15)
        self.emu.stop()

    def cpu_seconds(self) -> float:
        return sum(t[1] for t in self.threads().values())

    def wakeups(self) -> int:
        """Context switches of all threads so far: every wakeup is one."""
        return sum(t[2] for t in self.threads().values())

    def threads(self) -> Dict[int, Tuple[str, float, int]]:
        """Per thread: (name, CPU seconds, context switches) so far, from /proc/<pid>/task.

        CPU time is the scheduler's own count in ns (``schedstat``), not ``stat``'s
        clock ticks: those are sampled at 100 Hz, too coarse for a thread that wakes
        for 50 us a few hundred times a second."""
        out: Dict[int, Tuple[str, float, int]] = {}
        base = "/proc/{}/task".format(self.pid)
        for tid in os.listdir(base):
            try:
                with open(os.path.join(base, tid, "comm")) as f:
                    name = f.read().strip()
                with open(os.path.join(base, tid, "schedstat")) as f:
                    cpu_ns = int(f.read().split()[0])
                with open(os.path.join(base, tid, "status")) as f:
                    switches = sum(int(line.split()[1]) for line in f
                                   if line.startswith(("voluntary_ctxt_switches",
                                                       "nonvoluntary_ctxt_switches")))
            except OSError:
                continue          # the thread ended in between
            out[int(tid)] = (name, cpu_ns / 1e9, switches)
        return out

    def rss_kib(self) -> int:
        with open("/proc/{}/status".format(self.pid)) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return -1


def thread_shares(before: Dict[int, Tuple[str, float, int]],
                  after: Dict[int, Tuple[str, float, int]],
                  seconds: float) -> List[Tuple[str, str, float, float]]:
    """(thread id, comm name, CPU % of a core, wakeups/s) over a window, busiest first."""
    rows = []
    for tid, (name, cpu, switches) in after.items():
        _, cpu0, sw0 = before.get(tid, (name, 0.0, 0))
        rows.append((str(tid), name, 100.0 * (cpu - cpu0) / seconds, (switches - sw0) / seconds))
    return sorted(rows, key=lambda row: (-row[2], -row[3]))
