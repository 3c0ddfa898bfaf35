#!/usr/bin/env python3
"""Where the ROS 1 node's start-up goes: process start -> first command obeyed, by phase.

``startup_phases.py [RUNS]`` (in dev/rosenv) starts a private roscore and a publisher
repeating a command every 5 ms on /obey/CtrlCmd (the bench's ``obey_commands``), then
starts the node RUNS times (5) on a silent emulated port and prints, per phase, the
median time since the process started: rospy imported, the node's modules imported,
``rospy.init_node``, each publisher, subscriber and service made (with its own time), the
driver made and started, the first command received and the first frame obeying it.
The node's modules are byte-compiled first, as an installed node's are;
``--no-byte-code`` runs a copy of them that has none, as a clone run with
PYTHONDONTWRITEBYTECODE (dev/rosenv) compiles them at every start.
"""
from __future__ import annotations

import argparse
import os
import shutil
import signal
import statistics
import sys
import tempfile
import threading
import time
from typing import Dict, List

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: The node's process imports the node from here (a copy without byte code, or ROOT).
TREE = "MCTRL_PHASES_TREE"

PHASE = "PHASE"


def timed_node() -> int:
    """In the node's process: wrap rospy's registrations and the driver's steps so that
    each says when it ended (to stderr), then run the node as its script does."""
    t0 = float(os.environ["MCTRL_PHASES_T0"])

    def say(what: str) -> None:
        # one unbuffered write per line: lines from the node's threads never interleave
        os.write(2, "{} {:.1f} {}\n".format(PHASE, (time.time() - t0) * 1000.0,
                                             what).encode())
    say("the interpreter up")
    sys.path.insert(0, os.environ[TREE])
    import rospy
    say("rospy imported")
    from mctrl_node.ros import node, startup
    say("the node's modules imported")
    for name in ("Publisher", "Subscriber", "Service"):
        cls = getattr(rospy, name)
        made = cls.__init__

        def init(self, topic, *args, _made=made, _name=name, **kwargs):
            begun = time.time()
            _made(self, topic, *args, **kwargs)
            say("{} {} ({:.1f} ms)".format(_name, topic, (time.time() - begun) * 1000.0))
        cls.__init__ = init
    init_node = rospy.init_node

    def init_timed(*args, **kwargs):
        say("init_node begins")
        init_node(*args, **kwargs)
        say("init_node done")
    rospy.init_node = init_timed
    start = node.Driver.start

    def start_timed(self):
        say("the driver made")
        start(self)
        say("the driver started")
    node.Driver.start = start_timed  # type: ignore[method-assign]
    on_ctrlcmd = node.NodeCore.on_ctrlcmd
    first = threading.Event()

    def on_timed(self, entries):
        if not first.is_set():
            first.set()
            say("the first command received")
        on_ctrlcmd(self, entries)
    node.NodeCore.on_ctrlcmd = on_timed  # type: ignore[method-assign]
    return startup.main(["MCtrlNode"] + sys.argv[2:])


def one_start(env: Dict[str, str], log: str) -> Dict[str, float]:
    """Start the node once on a silent port: ms since its start per phase."""
    from ros1_bench import OBEY_RPM

    from mctrl_node.sim import emulator, harness
    emu = emulator.Emulator().start()
    emu.faults.silent = True
    try:
        env = dict(env, MCTRL_PHASES_T0=repr(time.time()))
        t0 = time.monotonic()
        proc = harness.spawn([sys.executable, os.path.abspath(__file__), "--in-node",
                              emu.path, "115200", "1", "1", "__ns:=/obey"], env, log)
        obeyed = emu.wait_for(lambda: any(r.command.left_rpm == OBEY_RPM
                                          for r in emu.received), 30.0)
        status = harness.stop_process(proc, signal.SIGINT, timeout=15.0)
        if not obeyed or status != 0:
            raise SystemExit("the node {} (status {}): see {}".format(
                "ended badly" if obeyed else "obeyed no command in 30 s", status, log))
        at = next(r.time for r in emu.received if r.command.left_rpm == OBEY_RPM)
    finally:
        emu.stop()
    phases: Dict[str, float] = {}
    with open(log) as f:
        for line in f:
            if line.startswith(PHASE):
                _, ms, what = line.rstrip("\n").split(" ", 2)
                what, _, took = what.partition(" (")
                phases[what] = float(ms)
                if took:
                    phases[what + ", its own ms"] = float(took.split()[0])
    phases["the first frame obeying it"] = (at - t0) * 1000.0
    return phases


def main() -> int:
    if sys.argv[1:2] == ["--in-node"]:
        return timed_node()
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="?", type=int, default=5)
    ap.add_argument("--no-byte-code", action="store_true",
                    help="compile the node's modules at each start, as PYTHONDONTWRITEBYTECODE "
                         "leaves a clone")
    args = ap.parse_args()
    sys.path.insert(0, ROOT)
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import rospy
    from ros1_bench import obey_commands

    from drivers import byte_compile
    from mctrl_node.sim.roscore import RosCore
    copy = tempfile.TemporaryDirectory()
    if args.no_byte_code:
        shutil.copytree(os.path.join(ROOT, "mctrl_node"), os.path.join(copy.name, "mctrl_node"),
                        ignore=shutil.ignore_patterns("__pycache__"))
    else:
        byte_compile()
    core = RosCore().start()
    try:
        os.environ.update(core.env())
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1",
                   **{TREE: copy.name if args.no_byte_code else ROOT})
        rospy.init_node("mctrl_phases", anonymous=True, disable_signals=True)
        runs: List[Dict[str, float]] = []
        with obey_commands(rospy), tempfile.TemporaryDirectory() as logs:
            for i in range(args.runs):
                runs.append(one_start(env, os.path.join(logs, "node{}.log".format(i))))
    finally:
        core.stop()
        copy.cleanup()
    print("ms since the process started, median of {} starts{}:".format(
        args.runs, " without byte code" if args.no_byte_code else ""))
    for what in (w for w in runs[-1] if not w.endswith(", its own ms")):
        took = [r[what + ", its own ms"] for r in runs if what + ", its own ms" in r]
        print("{:8.1f}  {}{}".format(statistics.median(r[what] for r in runs), what,
                                     " ({:.1f} ms)".format(statistics.median(took))
                                     if took else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
