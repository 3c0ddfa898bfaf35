#!/usr/bin/env python3
"""``make bench``: the node beside the lean rospy floor and the C++ twin, in one run.

The three drivers (bench/drivers.py) run at once on one private roscore, each on its
own silent emulator (the benchmark writes the feedback itself). Every command is one
publish on /CtrlCmd that all three receive in the same instant, and every feedback
frame is written to the three ports in the same instant, so latencies are compared on
paired samples. Prints a table and writes the same as JSON to bench-results/.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import random
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from typing import Any, Callable, Dict, Iterator, List, Optional

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "bench"))

import gil_share  # noqa: E402
from goals import Goal, ros1_goals  # noqa: E402
from goals import lines as goal_lines  # noqa: E402
from goals import records as goal_records  # noqa: E402

import meter as meter_mod  # noqa: E402
from drivers import (  # noqa: E402
    BASELINE,
    Driver,
    baseline_node,
    build_twin,
    byte_compile,
    ros1_command,
    thread_shares,
    with_baseline,
)
from mctrl_node.core import chassis  # noqa: E402
from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.core.settings import Settings  # noqa: E402
from mctrl_node.sim import emulator, harness  # noqa: E402
from mctrl_node.sim.roscore import RosCore  # noqa: E402
from report import table  # noqa: E402

LINE_FPS = p.BAUD_DEFAULT / (p.FEEDBACK_LEN * p.BITS_PER_BYTE)     # 221.5 frames/s


def pct(values: List[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q / 100.0 * (len(s) - 1))))] if s else float("nan")


def summary(values: List[float]) -> Dict[str, float]:
    return {"n": len(values), "p50": pct(values, 50), "p99": pct(values, 99),
            "max": max(values) if values else float("nan")}


def wait(pred: Callable[[], bool], timeout: float) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.01)
    return False


# --- the frame path, in process ---------------------------------------------------------
#: Rounds of bench/frame_path.py per clone, taken in turn (the best round counts: a
#: shared machine's other load only ever adds).
FRAME_PATH_ROUNDS = 3


def bench_frame_path(rounds: int = FRAME_PATH_ROUNDS,
                     frames: int = 20000) -> Dict[str, Dict[str, float]]:
    """The node's per-frame Python cost, in process (bench/frame_path.py): this clone's,
    and the baseline clone's when there is one, in turn; best and median chunk, us."""
    trees = {"node": ROOT}
    if BASELINE:
        trees["base"] = BASELINE
    found: Dict[str, List[List[float]]] = {name: [] for name in trees}
    for _ in range(rounds):
        for name, tree in trees.items():
            res = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "frame_path.py"),
                                  "--tree", tree, "--frames", str(frames), "--json"],
                                 capture_output=True, text=True, timeout=300)
            if res.returncode != 0:
                raise RuntimeError("bench/frame_path.py --tree {}: {}".format(
                    tree, res.stderr.strip().splitlines()[-1:]))
            found[name].append(json.loads(res.stdout))
    return {name: {"best_us": min(r[0] for r in runs),
                   "median_us": sorted(r[1] for r in runs)[len(runs) // 2]}
            for name, runs in found.items()}


# --- the parser and the encoder ---------------------------------------------------------
def bench_parser(seconds: float = 2.0) -> Dict[str, float]:
    rng = random.Random(7)
    parts = []
    for i in range(4000):
        if rng.random() < 0.05:     # some garbage: 5 % of frames preceded by 1..40 bytes
            parts.append(bytes(rng.getrandbits(8) for _ in range(rng.randrange(1, 40))))
        parts.append(p.encode_feedback(p.make_feedback((i, 2 * i, 3 * i, 4 * i))))
    stream = b"".join(parts)
    chunks = [stream[i:i + 64] for i in range(0, len(stream), 64)]   # reads of a busy line
    frames = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        parser = p.FeedbackParser()
        for c in chunks:
            frames += len(parser.feed(c))
    parse_fps = frames / (time.perf_counter() - t0)
    n = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for rpm in range(-1000, 1000):
            p.encode_command(rpm, -rpm)
        n += 2000
    return {"parse_fps": parse_fps, "parse_vs_line": parse_fps / LINE_FPS,
            "encode_per_s": n / (time.perf_counter() - t0)}


# --- the three drivers, side by side ---------------------------------------------------
class SideBase:
    """The drivers, and when this process received each feedback frame from them; a
    generation's side adds its CtrlCmd publisher (``pub``) and subscribers."""

    def __init__(self, drivers: List[Driver]) -> None:
        self.drivers = drivers
        self.recv: Dict[str, Dict[int, float]] = {d.name: {} for d in drivers}
        self._lock = threading.Lock()
        self.pub: Any = None
        self.subs: List[Any] = []

    @staticmethod
    def subscribers(pub: Any) -> int:
        """How many subscribers ``pub`` has, in this side's ROS."""
        raise NotImplementedError

    @staticmethod
    def publishers(sub: Any) -> int:
        """How many publishers ``sub`` has, in this side's ROS."""
        raise NotImplementedError

    def _on_fb(self, msg, name: str) -> None:
        t = time.monotonic()
        with self._lock:
            self.recv[name][msg.cnt[0].encounter] = t

    def up(self, timeout: float = 40.0) -> bool:
        return wait(lambda: all(d.emu.received for d in self.drivers) and self.matched(),
                    timeout)

    def command(self, rpm: int) -> Dict[str, float]:
        """Publish (rpm, rpm) once; when, per driver (one publish reaches all)."""
        msg = self.message(rpm)
        t = time.monotonic()
        self.pub.publish(msg)
        return {d.name: t for d in self.drivers}

    #: The RPM field of dgvmsg/DriverNode in this generation (VRPM, vrpm).
    RPM_FIELD = "VRPM"

    def matched(self) -> bool:
        """Every driver subscribes our CtrlCmd, and we receive from every driver."""
        return (self.subscribers(self.pub) >= len(self.drivers) and
                all(self.publishers(s) > 0 for s in self.subs))

    def message(self, rpm: int):
        from dgvmsg.msg import DriverNode, DriverVelocity
        return DriverVelocity(driver=[DriverNode(**{"add": a, self.RPM_FIELD: rpm})
                                      for a in (chassis.ADDR_LEFT, chassis.ADDR_RIGHT)])


class Side(SideBase):
    """ROS 1: a CtrlCmd publisher per driver and the feedback subscribers (rospy).

    rospy writes one publish to its subscribers one after the other, in the order they
    connected, so one shared publisher favours whichever driver connected first (the
    directly started floors, before rosrun's node): each driver has its own topic, and
    each command goes to them in turn, first one driver first, then the next."""

    def __init__(self, rospy, drivers: List[Driver]) -> None:
        from nav_msgs.msg import Odometry

        from dgvmsg.msg import DriverVelocity, EncounterV
        super().__init__(drivers)
        self.pubs = [rospy.Publisher("/{}/CtrlCmd".format(d.name), DriverVelocity,
                                     queue_size=1, tcp_nodelay=True) for d in drivers]
        self.pub = self.pubs[0]
        self._turn = 0
        self.subs = [rospy.Subscriber("/{}/DriverEncounterS".format(d.name), EncounterV,
                                      self._on_fb, callback_args=d.name, queue_size=500,
                                      tcp_nodelay=True) for d in drivers if d.feedback]
        # every feature on: one subscriber on each driver's odometry
        self.odom = [rospy.Subscriber("/{}/odom".format(d.name), Odometry, lambda _m: None,
                                      queue_size=10) for d in drivers if d.feedback]
        self.subs += self.odom

    @staticmethod
    def subscribers(pub: Any) -> int:
        return pub.get_num_connections()

    @staticmethod
    def publishers(sub: Any) -> int:
        return sub.get_num_connections()

    def matched(self) -> bool:
        return (all(self.subscribers(p) > 0 for p in self.pubs) and
                all(self.publishers(s) > 0 for s in self.subs))

    def command(self, rpm: int) -> Dict[str, float]:
        msg = self.message(rpm)
        n = len(self.drivers)
        self._turn = (self._turn + 1) % n
        out: Dict[str, float] = {}
        for i in range(n):
            k = (self._turn + i) % n
            out[self.drivers[k].name] = time.monotonic()
            self.pubs[k].publish(msg)
        return out

    def close(self) -> None:
        for s in self.subs:
            s.unregister()
        for pub in self.pubs:
            pub.unregister()


def feedback_pacer(side: SideBase, rate: float, stop: threading.Event, sent: Dict[int, float],
                   start_id: int) -> threading.Thread:
    """The same feedback frame (a unique LF count) to every port that is read, in the same
    instant."""
    readers = [d for d in side.drivers if d.feedback]

    def run() -> None:
        k, period, nxt = start_id, 1.0 / rate, time.monotonic()
        while not stop.is_set():
            frame = p.encode_feedback(p.make_feedback((k, 0, 0, 0)))
            sent[k] = time.monotonic()
            turn = k % len(readers)            # each driver's port first in turn
            for d in readers[turn:] + readers[:turn]:
                d.emu.inject(frame)
            k += 1
            nxt += period
            delay = nxt - time.monotonic()
            if delay > 0:
                stop.wait(delay)
            else:
                nxt = time.monotonic()
    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


def first_frames(emu: emulator.Emulator, sent: Dict[int, float]) -> Dict[int, float]:
    """Per RPM value sent: latency of its first frame on this port after its publish."""
    out: Dict[int, float] = {}
    for r in list(emu.received):
        v = r.command.left_rpm
        if v in sent and v not in out and r.time >= sent[v]:
            out[v] = r.time - sent[v]
    return out


#: Each latency sample is the first frame carrying its own RPM value: values 1 .. below
#: the stall rule's threshold, since the bench's feedback never follows a command (the
#: rule watches every frame, its cost is in every figure, and it never stops the node).
LATENCY_VALUES = Settings().stall_rpm - 1


def paced(nxt: float, period: float) -> float:
    """Sleep until the next command's moment, ``period`` after ``nxt``; from now on when
    that is past. Never a burst to catch up: commands closer than a frame's time on the
    wire are superseded by the newest (the node writes the latest, never a queue), so a
    burst measures the line, not a driver, and took every driver's p99 (15 commands a
    block, 5 % of the samples, published 0.4 ms apart after each 0.3 s collection)."""
    nxt += period
    delay = nxt - time.monotonic()
    if delay <= 0:
        return time.monotonic()
    time.sleep(delay)
    return nxt


def bench_latency(side: SideBase, commands: int, rate: float) -> Dict[str, Dict]:
    """Paired /CtrlCmd -> pty and pty -> DriverEncounterS latencies, per driver."""
    names = [d.name for d in side.drivers]
    cmd: Dict[str, List[float]] = {n: [] for n in names}
    sent_fb: Dict[int, float] = {}
    stop = threading.Event()
    pacer = feedback_pacer(side, rate, stop, sent_fb, start_id=1)
    sent: Dict[str, Dict[int, float]] = {n: {} for n in names}
    nxt = time.monotonic()
    for i in range(commands):
        rpm = 1 + (i % LATENCY_VALUES)
        for name, t in side.command(rpm).items():
            sent[name][rpm] = t
        nxt = paced(nxt, 1.0 / rate)
        if i % LATENCY_VALUES == LATENCY_VALUES - 1 or i == commands - 1:
            time.sleep(0.3)
            for d in side.drivers:
                cmd[d.name] += first_frames(d.emu, sent[d.name]).values()
                d.emu.received.clear()        # values repeat: keep them unique
                sent[d.name].clear()
            nxt = time.monotonic()            # on from now: no burst to catch up
    stop.set()
    pacer.join()
    time.sleep(0.5)
    out: Dict[str, Dict] = {}
    with side._lock:
        for d in side.drivers:
            n = d.name
            out[n] = {"command": summary(cmd[n]), "lost_commands": commands - len(cmd[n])}
            if d.feedback:
                fb = [side.recv[n][k] - t for k, t in sent_fb.items() if k in side.recv[n]]
                out[n].update(feedback=summary(fb), lost_feedback=len(sent_fb) - len(fb))
    return out


def bench_cpu(side: SideBase, cmd_rate: float, fb_rate: float,
              window: float) -> Dict[str, Dict]:
    """CPU of each driver over the same window and load; wakeups; the node's threads."""
    before = {d.name: (d.cpu_seconds(), d.wakeups(), d.threads()) for d in side.drivers}
    t0 = time.monotonic()
    stop = threading.Event()
    pacer = feedback_pacer(side, fb_rate, stop, {}, start_id=2 * 10 ** 8)
    i = 0
    while time.monotonic() - t0 < window:
        if cmd_rate > 0:
            side.command(100 + i % 100)
            i += 1
            time.sleep(1.0 / cmd_rate)
        else:
            time.sleep(0.1)
    seconds = time.monotonic() - t0
    out: Dict[str, Dict] = {}
    for d in side.drivers:
        cpu0, wake0, threads0 = before[d.name]
        out[d.name] = {"cpu_percent": 100.0 * (d.cpu_seconds() - cpu0) / seconds,
                       "wakeups_per_s": (d.wakeups() - wake0) / seconds,
                       "threads": thread_shares(threads0, d.threads(), seconds),
                       "rss_kib": d.rss_kib()}
    stop.set()
    pacer.join()
    return out


def bench_gil(side: SideBase, seconds: float, workdir: str) -> Dict:
    """What holds the node's GIL under the 10/50 Hz load (bench/gil_share.py): the causes
    and their shares of the time, or why they could not be sampled."""
    node = side.drivers[0]
    raw = os.path.join(workdir, "gil-{}.raw".format(node.name))
    why: List[Optional[str]] = []
    spy = threading.Thread(target=lambda: why.append(gil_share.record(node.pid, seconds, raw)),
                           daemon=True)
    spy.start()
    bench_cpu(side, 10.0, 50.0, seconds + 1.0)     # the same load; its figures not kept
    spy.join()
    if why[0] is not None:
        return {"why": why[0]}
    return {"seconds": seconds, "shares": gil_share.shares(raw, seconds)}


def thread_names(pid: int) -> Dict[str, str]:
    """Native thread id -> Python thread name, from py-spy where it is installed."""
    spy = shutil.which("py-spy") or os.path.join(os.path.dirname(sys.executable), "py-spy")
    if not os.path.exists(spy):
        return {}
    res = subprocess.run([spy, "dump", "--pid", str(pid)], capture_output=True, text=True,
                         timeout=30)
    out: Dict[str, str] = {}
    for m in re.finditer(r'Thread (0x[0-9A-Fa-f]+|\d+) \([^)]*\): "([^"]+)"', res.stdout):
        key = m.group(1)
        out[str(int(key, 16)) if key.startswith("0x") else key] = m.group(2)
    return out


def run_side(core: RosCore, workdir: str, rospy, args: argparse.Namespace,
             twin: Optional[str], gil: bool = False) -> Dict:
    """One round: the drivers started afresh, the latency and CPU windows; ``gil``, what
    holds the node's GIL too (py-spy beside it: not in the windows timed)."""
    names = with_baseline(["node", "floor", "relay"] + (["twin"] if twin else []))
    drivers = [Driver(n, ros1_command(n, twin), core.env(), workdir) for n in names]
    side = Side(rospy, drivers)
    try:
        if not side.up():
            raise RuntimeError("the drivers did not come up; see " + workdir)
        time.sleep(1.0)
        out: Dict = {"rss_start_kib": {d.name: d.rss_kib() for d in drivers}}
        out["latency"] = bench_latency(side, args.commands, args.rate)
        out["cpu_10hz_cmd_50hz_fb"] = bench_cpu(side, 10.0, 50.0, args.cpu_seconds)
        out["cpu_line_rate_fb"] = bench_cpu(side, 0.0, LINE_FPS, args.cpu_seconds)
        if gil:
            out["gil"] = bench_gil(side, args.cpu_seconds, workdir)
        # what the odometry topic costs: the same load with nobody on /node/odom
        for sub in side.odom:
            side.subs.remove(sub)
            sub.unregister()
        time.sleep(1.0)
        out["cpu_10hz_cmd_50hz_fb_no_odom"] = bench_cpu(side, 10.0, 50.0, args.cpu_seconds)
        if gil:
            out["gil_no_odom"] = bench_gil(side, args.cpu_seconds, workdir)
        out["node_thread_names"] = thread_names(drivers[0].pid)
        out["floor_thread_names"] = thread_names(drivers[1].pid)
        return out
    finally:
        side.close()
        for d in drivers:
            d.stop()


# --- the node alone: keepalive under load, start-up --------------------------------------
def bench_keepalive(node_cmd: Callable[[str], List[str]], env: Dict[str, str], workdir: str,
                    seconds: float, hog: bool) -> Dict[str, object]:
    """Gaps between control frames with no command at all, timed by bench/meter.py in a
    process of its own (so the benchmark's threads cannot inflate them)."""
    name = "hog" if hog else "idle"
    out = os.path.join(workdir, "meter-{}.json".format(name))
    settle = 4.0
    meter = subprocess.Popen([sys.executable, os.path.join(ROOT, "bench", "meter.py"),
                              str(seconds + settle), out], stdout=subprocess.PIPE)
    assert meter.stdout is not None
    path = meter.stdout.readline().decode().strip()
    node = harness.spawn(node_cmd(path), env,
                         os.path.join(workdir, "keepalive-{}.log".format(name)))
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
            for _ in range(2 if hog else 0)]
    try:
        meter.wait(meter_mod.FIRST_FRAME_WAIT + seconds + settle + 30)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
        harness.stop_process(node, signal.SIGINT, timeout=15)
    with open(out) as f:
        data = json.load(f)
    times = data["times"]
    times = [t for t in times if t >= times[0] + settle] if times else []
    res: Dict[str, object] = dict(summary([b - a for a, b in zip(times, times[1:])]))
    res["meter_priority"] = data["priority"]
    return res


def bench_startup(core: RosCore, workdir: str, runs: int) -> Dict[str, Dict]:
    """rosrun -> first control frame; beside it the floor of any rospy driver: rosrun of
    a trivial Python tool, and importing rospy with the message modules."""
    starts: Dict[str, Callable[[str], List[str]]] = {
        "node": lambda tty: ["rosrun", "MCtrlNode", "MCtrlNode", tty, "115200", "1", "1"]}
    if BASELINE:   # paired, run by run: this clone's scripts/MCtrlNode and the baseline's
        starts["node_direct"] = lambda tty: [sys.executable, os.path.join(
            ROOT, "scripts", "MCtrlNode"), tty, "115200", "1", "1"]
        starts["base"] = baseline_node
    times: Dict[str, List[float]] = {name: [] for name in starts}
    for i in range(runs):
        for name, start in starts.items():
            t = first_frame_after_start(start, core.env(),
                                        os.path.join(workdir, "startup-{}{}.log".format(name, i)))
            if t is not None:
                times[name].append(t)
    imports = "import rospy, dgvmsg.msg, geometry_msgs.msg, std_srvs.srv, nav_msgs.msg"
    out = {name: summary(t) for name, t in times.items()}
    out.update(rosrun_trivial=summary(_timed(["rosrun", "MCtrlNode", "mctrl-tool", "encode",
                                              "--rpm", "0", "0"], core, runs)),
               import_rospy=summary(_timed(["/usr/bin/python3", "-c", imports], core, runs)))
    return out


def bench_obeyed(rospy, env: Dict[str, str], workdir: str, runs: int) -> Dict[str, Dict]:
    """Process start -> first command obeyed: the node (its script, started directly
    as the floor is) and the rospy floor, run by run in turn, each on a silent port
    while a publisher already on its CtrlCmd repeats a command every 5 ms."""
    starts: Dict[str, Callable[[str], List[str]]] = {
        "node": lambda tty: [sys.executable, os.path.join(ROOT, "scripts", "MCtrlNode"), tty,
                             "115200", "1", "1", "__ns:=/obey"],
        "floor": lambda tty: [sys.executable, os.path.join(ROOT, "bench", "rospy_floor.py"),
                              tty, "__ns:=/obey"]}
    times: Dict[str, List[float]] = {name: [] for name in starts}
    with obey_commands(rospy):
        for i in range(runs):
            for name, start in starts.items():
                t = first_obeyed(start, env, os.path.join(
                    workdir, "obeyed-{}{}.log".format(name, i)))
                if t is not None:
                    times[name].append(t)
    return {name: summary(t) for name, t in times.items()}


#: The command bench_obeyed repeats: any RPM a stop frame does not carry.
OBEY_RPM = 123


@contextlib.contextmanager
def obey_commands(rospy) -> Iterator[None]:
    """While inside: a publisher on /obey/CtrlCmd repeating OBEY_RPM every 5 ms, there
    before a driver starts, as a commander already running is."""
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub = rospy.Publisher("/obey/CtrlCmd", DriverVelocity, queue_size=1, tcp_nodelay=True)
    msg = DriverVelocity(driver=[DriverNode(add=a, VRPM=OBEY_RPM)
                                 for a in (chassis.ADDR_LEFT, chassis.ADDR_RIGHT)])
    stop = threading.Event()

    def repeat() -> None:
        while not stop.wait(0.005):
            pub.publish(msg)
    sender = threading.Thread(target=repeat, daemon=True)
    sender.start()
    try:
        yield
    finally:
        stop.set()
        sender.join()
        pub.unregister()


def first_obeyed(start: Callable[[str], List[str]], env: Dict[str, str],
                 log: str) -> Optional[float]:
    """Seconds from starting a driver to its first frame carrying OBEY_RPM."""
    return first_frame_after_start(start, env, log, lambda c: c.left_rpm == OBEY_RPM)


def first_frame_after_start(start: Callable[[str], List[str]], env: Dict[str, str],
                            log: str, match: Callable[[p.Command], bool] = lambda c: True
                            ) -> Optional[float]:
    """Seconds from starting a driver on a silent emulator to its first control frame
    (the first that ``match`` takes)."""
    emu = emulator.Emulator().start()
    emu.faults.silent = True
    try:
        t0 = time.monotonic()
        proc = harness.spawn(start(emu.path), env, log)
        got = emu.wait_for(lambda: any(match(r.command) for r in emu.received), 30.0)
        harness.stop_process(proc, signal.SIGINT, timeout=15)
        if not got:
            return None
        return next(r.time for r in emu.received if match(r.command)) - t0
    finally:
        emu.stop()


def _timed(cmd: List[str], core: RosCore, runs: int) -> List[float]:
    out = []
    for _ in range(runs):
        t0 = time.monotonic()
        subprocess.run(cmd, env=core.env(), capture_output=True, timeout=60)
        out.append(time.monotonic() - t0)
    return out


def machine() -> str:
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f
                         if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return "{}, {} cores, {} {}, Python {}".format(model, os.cpu_count(), platform.system(),
                                                   platform.release(), platform.python_version())


def arguments(doc: str) -> argparse.ArgumentParser:
    """The options of both benchmarks (ros1_bench.py, ros2_bench.py)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3,
                    help="rounds of the side-by-side drivers, each started afresh (3)")
    ap.add_argument("--commands", type=int, default=1500,
                    help="latency samples per round (1500)")
    ap.add_argument("--rate", type=float, default=50.0, help="command/feedback rate (50 Hz)")
    ap.add_argument("--cpu-seconds", type=float, default=20.0, help="each CPU window (20 s)")
    ap.add_argument("--keepalive-seconds", type=float, default=60.0,
                    help="each keepalive window (60 s)")
    ap.add_argument("--startup-runs", type=int, default=5, help="start-up samples (5)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench-results"))
    return ap


def main(argv: Optional[List[str]] = None) -> int:
    args = arguments(__doc__).parse_args(argv)
    workdir = os.path.join(args.out, "logs")
    os.makedirs(workdir, exist_ok=True)
    t_start = time.monotonic()
    results: Dict = {"machine": machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S"),
                     "byte_compiled": byte_compile()}
    print("bench: parser ...", flush=True)
    results["parser"] = bench_parser()
    print("bench: the frame path in process ...", flush=True)
    results["frame_path"] = bench_frame_path()
    core = RosCore(log_dir=workdir).start()
    try:
        os.environ.update(core.env())
        twin, why = build_twin(workdir)
        results["twin"] = "built" if twin else why
        if not twin:
            print("bench: no C++ twin: {}; going on without it".format(why), flush=True)
        import rospy
        rospy.init_node("mctrl_bench", anonymous=True, disable_signals=True)
        results["rounds"] = []
        for i in range(args.rounds):
            print("bench: round {} of {}: node, floor, relay{} side by side ({} paired "
                  "commands at {:g} Hz, three {:g} s CPU runs), then start-up to the first "
                  "command obeyed ...".format(i + 1, args.rounds, ", twin" if twin else "",
                                              args.commands, args.rate, args.cpu_seconds),
                  flush=True)
            results["rounds"].append({
                "side": run_side(core, workdir, rospy, args, twin, gil=i == args.rounds - 1),
                "obeyed": bench_obeyed(rospy, core.env(), workdir, args.startup_runs)})
        results["side"] = results["rounds"][-1]["side"]      # the detailed table's
        print("bench: keepalive, {0:g} s idle and {0:g} s beside two CPU hogs ...".format(
            args.keepalive_seconds), flush=True)
        for key, hog in (("keepalive_idle", False), ("keepalive_cpu_hog", True)):
            results[key] = bench_keepalive(
                lambda tty: ["rosrun", "MCtrlNode", "MCtrlNode", tty, "115200", "1", "1"],
                core.env(), workdir, args.keepalive_seconds, hog=hog)
        print("bench: start-up ...", flush=True)
        results["startup"] = bench_startup(core, workdir, args.startup_runs)
        results["startup"]["obeyed"] = results["rounds"][-1]["obeyed"]
    finally:
        core.stop()
    results["seconds"] = time.monotonic() - t_start
    goals = ros1_goals(results)
    results["goals"] = goal_records(goals)
    report("MCtrlNode benchmark (the detail: round {})".format(args.rounds), results,
           table(results), args.out, "bench", "latest.json")
    write_goals(goals, args.out)
    return 0


def write_goals(goals: List[Goal], out: str) -> None:
    """Print the goals round by round with pass / MISS, and write them to goals.json."""
    print("\nEach figure of the node over its floor's in the same round; the median of "
          "the rounds against the limit:")
    print("\n".join(goal_lines(goals)))
    with open(os.path.join(out, "goals.json"), "w") as f:
        json.dump(goal_records(goals), f, indent=2)


def report(title: str, results: Dict, lines: List[str], out: str, prefix: str,
           latest: str) -> None:
    """Print the table and write the results as JSON, stamped and as ``latest``."""
    print("\n{} on {} ({:.0f} s)".format(title, results["machine"], results["seconds"]))
    print("\n".join(lines))
    for name in ("{}-{}.json".format(prefix, time.strftime("%Y%m%d-%H%M%S")), latest):
        with open(os.path.join(out, name), "w") as f:
            json.dump(results, f, indent=2)
    print("\nwritten to {}".format(os.path.join(out, latest)))


if __name__ == "__main__":
    sys.exit(main())
