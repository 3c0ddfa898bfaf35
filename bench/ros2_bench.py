#!/usr/bin/env python3
"""``make bench``, ROS 2 part: the rclpy node beside the lean rclpy floor, in one run.

Runs in the ROS 2 environment (``bash dev/ros2env python3 bench/ros2_bench.py``), with the
methods of bench/ros1_bench.py: one CtrlCmd publish that both drivers receive in the same
instant, feedback frames written to both ports in the same instant (paired samples),
CPU from schedstat. ``--ros1 FILE`` (ros1_bench.py's latest.json) adds the ROS 1 node beside.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import threading
import time
from typing import Dict, List, Optional, Tuple

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "bench"))

from goals import from_records, records, ros2_goals  # noqa: E402
from ros1_bench import (  # noqa: E402
    SideBase,
    arguments,
    bench_cpu,
    bench_keepalive,
    bench_latency,
    machine,
    report,
    summary,
    thread_names,
    write_goals,
)

from drivers import Driver, byte_compile, ros2_command, with_baseline  # noqa: E402
from mctrl_node.sim import emulator, harness  # noqa: E402
from report import table2  # noqa: E402

#: A lifecycle label no state has (the node answers success false and does nothing), and
#: how long it waits for its answer before it goes again, s.
PROBE = "probe"
RESEND_S = 2.0


class Side2(SideBase):
    """ROS 2: this process's CtrlCmd publisher and feedback subscribers (rclpy), spun on
    a thread of its own."""

    def __init__(self, drivers: List[Driver]) -> None:
        import rclpy
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor

        from dgvmsg.msg import DriverVelocity, EncounterV
        from mctrl_node.ros2 import qos
        super().__init__(drivers)
        rclpy.init()
        self.node = rclpy.create_node("mctrl_bench")
        self.pub = self.node.create_publisher(DriverVelocity, "/CtrlCmd", qos.COMMAND)
        self.subs = [self.node.create_subscription(
            EncounterV, "/{}/DriverEncounterS".format(d.name),
            lambda m, n=d.name: self._on_fb(m, n), 500) for d in drivers]
        self.odom = [self.node.create_subscription(Odometry, "/{}/odom".format(d.name),
                                                   lambda _m: None, 10)
                     for d in drivers if d.feedback]
        self.subs += self.odom
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()

    RPM_FIELD = "vrpm"

    @staticmethod
    def subscribers(pub) -> int:
        return pub.get_subscription_count()

    @staticmethod
    def publishers(sub) -> int:
        return sub.get_publisher_count()

    def activate(self, name: str, timeout: float = 30.0) -> bool:
        """configure, then activate, the managed node in namespace ``/<name>``. First a
        label no state has, sent again each RESEND_S until answered: a server drops its
        answer while it has not yet discovered this client's reader (rmw_fastrtps waits
        100 ms for that), and a transition cannot be sent twice."""
        from lifecycle_msgs.srv import ChangeState
        client = self.node.create_client(ChangeState, "/{}/MCtrlNode/change_state".format(name))

        def answered(label: str, again: float) -> Optional[bool]:
            request = ChangeState.Request()
            request.transition.label = label
            futures = []
            end = time.monotonic() + timeout
            while time.monotonic() < end:
                futures.append(client.call_async(request))
                until = min(end, time.monotonic() + again)
                while not any(f.done() for f in futures) and time.monotonic() < until:
                    time.sleep(0.01)
                done = [f for f in futures if f.done()]
                if done:
                    return bool(done[0].result().success)
            return None
        try:
            if not client.wait_for_service(timeout_sec=timeout) or \
                    answered(PROBE, RESEND_S) is None:
                return False
            return all(answered(label, timeout) for label in ("configure", "activate"))
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        import rclpy
        self._executor.shutdown(timeout_sec=5.0)
        self._thread.join(5.0)
        self.node.destroy_node()
        rclpy.shutdown()


def bench_startup2(workdir: str, runs: int) -> Dict[str, Dict]:
    """The node's command line -> first control frame."""
    out = []
    for i in range(runs):
        emu = emulator.Emulator().start()
        emu.faults.silent = True
        t0 = time.monotonic()
        proc = harness.spawn(ros2_command("node")(emu.path), dict(os.environ),
                             os.path.join(workdir, "startup2-{}.log".format(i)))
        if emu.wait_for(lambda: len(emu.received) > 0, 30.0):
            out.append(emu.received[0].time - t0)
        harness.stop_process(proc, timeout=15)
        emu.stop()
    return {"node": summary(out)}


def run_round(args: argparse.Namespace, workdir: str) -> Dict:
    """The drivers side by side, started afresh: latency and the two CPU windows."""
    drivers = [Driver(n, ros2_command(n), dict(os.environ), workdir)
               for n in with_baseline(["node", "floor", "managed"])]
    side = Side2(drivers)
    out: Dict = {}
    try:
        if not side.activate("managed") or not side.up():
            raise RuntimeError("the ROS 2 drivers did not come up; see " + workdir)
        time.sleep(1.0)
        out["rss_start_kib"] = {d.name: d.rss_kib() for d in drivers}
        out["latency"] = bench_latency(side, args.commands, args.rate)
        out["cpu_10hz_cmd_50hz_fb"] = bench_cpu(side, 10.0, 50.0, args.cpu_seconds)
        # what the odometry topic costs: the same load with nobody on /node/odom
        for sub in side.odom:
            side.subs.remove(sub)
            side.node.destroy_subscription(sub)
        time.sleep(1.0)
        out["cpu_10hz_cmd_50hz_fb_no_odom"] = bench_cpu(side, 10.0, 50.0, args.cpu_seconds)
        out["node_thread_names"] = thread_names(drivers[0].pid)
        out["floor_thread_names"] = thread_names(drivers[1].pid)
    finally:
        side.close()
        for d in drivers:
            d.stop()
    return out


def run(args: argparse.Namespace, workdir: str) -> Tuple[Dict, List[Dict]]:
    """The rounds, then the node alone: keepalive, start-up. The detailed table's figures
    (the last round's, and the node alone), and the rounds."""
    rounds = []
    for i in range(args.rounds):
        print("bench2: round {} of {} ...".format(i + 1, args.rounds), flush=True)
        rounds.append(run_round(args, workdir))
    out = dict(rounds[-1])
    for key, hog in (("keepalive_idle", False), ("keepalive_cpu_hog", True)):
        out[key] = bench_keepalive(lambda tty: ros2_command("node")(tty)[:5],
                                   dict(os.environ), workdir, args.keepalive_seconds, hog)
    out["startup"] = bench_startup2(workdir, args.startup_runs)
    return out, rounds


def ros1_results(path: str) -> Tuple[Optional[Dict], str]:
    """ros1_bench.py's results, or why they cannot stand beside this run's goals."""
    try:
        with open(path) as f:
            ros1 = json.load(f)
    except (OSError, ValueError) as err:
        return None, "cannot be read ({})".format(err)
    if "rounds" not in ros1 or "goals" not in ros1:
        return None, ("written by a bench without rounds: run bench/ros1_bench.py again "
                      "(make bench runs both)")
    return ros1, ""


def main(argv: Optional[List[str]] = None) -> int:
    ap = arguments(__doc__)
    ap.add_argument("--ros1", help="ros1_bench.py's JSON, to print the ROS 1 node beside")
    args = ap.parse_args(argv)
    ros1 = None
    if args.ros1:
        ros1, why = ros1_results(args.ros1)
        if why:
            ap.error("--ros1 {}: {}".format(args.ros1, why))
    workdir = os.path.join(args.out, "logs2")
    os.makedirs(workdir, exist_ok=True)
    t_start = time.monotonic()
    print("bench2: ROS 2 {} node and rclpy floor side by side, {} rounds ({} paired commands "
          "at {:g} Hz, two {:g} s CPU runs each), then keepalive {:g} s idle and beside two "
          "CPU hogs ...".format(os.environ.get("ROS_DISTRO", "?"), args.rounds, args.commands,
                                args.rate, args.cpu_seconds, args.keepalive_seconds),
          flush=True)
    results: Dict = {"machine": machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S"),
                     "distro": os.environ.get("ROS_DISTRO", "?"), "byte_compiled": byte_compile()}
    results["ros2"], results["rounds"] = run(args, workdir)
    results["seconds"] = time.monotonic() - t_start
    goals = ros2_goals(results, ros1)
    results["goals"] = records(goals)
    report("MCtrlNode ROS 2 benchmark (the detail: round {})".format(args.rounds), results,
           table2(results, ros1), args.out, "bench2", "latest2.json")
    write_goals((from_records(ros1["goals"]) if ros1 else []) + goals, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
