#!/usr/bin/env python3
"""``make bench``: the node's figures beside their references, measured in one run.

Prints a table and writes the same as JSON to bench-results/ (git-ignored). The
emulator stands in for the controller (silent: the benchmark writes the feedback
itself), a private roscore on loopback for the master, and bench/floor.py for the
floor: the least any rospy driver must do on the same path.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import random
import signal
import subprocess
import sys
import threading
import time
from typing import Dict, List, Optional

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator, harness  # noqa: E402

KINDS = ("node", "floor")
LINE_FPS = 115200 / (p.FEEDBACK_LEN * p.BITS_PER_BYTE)        # 221.5 feedback frames/s
CLK_TCK = os.sysconf("SC_CLK_TCK")


def pct(values: List[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q / 100.0 * (len(s) - 1))))] if s else float("nan")


def summary(values: List[float]) -> Dict[str, float]:
    return {"n": len(values), "p50": pct(values, 50), "p99": pct(values, 99),
            "max": max(values) if values else float("nan")}


# --- 1: the parser and the encoder ------------------------------------------------------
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


# --- the processes ----------------------------------------------------------------------
class Rig:
    """roscore + silent emulator + (node or floor) + this process as a rospy client."""

    def __init__(self, core: harness.RosCore, workdir: str) -> None:
        self.core = core
        self.workdir = workdir
        self.emu: Optional[emulator.Emulator] = None
        self.proc: Optional["subprocess.Popen[bytes]"] = None
        self.recv: Dict[int, float] = {}
        self._lock = threading.Lock()

    def start(self, kind: str, feedback_rate: float = 20.0) -> None:
        self.emu = emulator.Emulator(history=400000).start()
        self.emu.faults.silent = True
        if kind == "node":
            cmd = ["rosrun", "MCtrlNode", "MCtrlNode", self.emu.path, "115200", "1", "1"]
        else:
            cmd = [sys.executable, os.path.join(ROOT, "bench", "floor.py"), self.emu.path]
        self.proc = harness.spawn(cmd, self.core.env(), os.path.join(self.workdir, kind + ".log"))
        self.feedback_rate = feedback_rate

    def stop(self) -> None:
        if self.proc is not None:
            harness.stop_process(self.proc, signal.SIGINT, timeout=15)
        if self.emu is not None:
            self.emu.stop()

    def cpu_seconds(self) -> float:
        with open("/proc/{}/stat".format(self.proc.pid)) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / CLK_TCK

    def rss_kib(self) -> int:
        with open("/proc/{}/status".format(self.proc.pid)) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return -1


def wait(pred, timeout: float) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.01)
    return False


def feedback_pacer(emu: emulator.Emulator, rate: float, stop: threading.Event,
                   sent: Dict[int, float], start_id: int = 1) -> threading.Thread:
    """Write feedback frames at ``rate`` with a unique LF count each; record write times."""
    def run() -> None:
        k = start_id
        period = 1.0 / rate
        nxt = time.monotonic()
        while not stop.is_set():
            frame = p.encode_feedback(p.make_feedback((k, 0, 0, 0)))
            sent[k] = time.monotonic()
            emu.inject(frame)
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


def bench_latency(rig: Rig, rospy, pub, commands: int, rate: float) -> Dict[str, Dict]:
    """2 and 3: /CtrlCmd -> pty, and pty -> /DriverEncounterS, at ``rate`` Hz each."""
    from dgvmsg.msg import DriverNode, DriverVelocity
    emu = rig.emu
    sent_cmd: Dict[int, float] = {}
    sent_fb: Dict[int, float] = {}
    cmd: List[float] = []
    stop = threading.Event()
    pacer = feedback_pacer(emu, rate, stop, sent_fb)
    period = 1.0 / rate
    nxt = time.monotonic()
    for i in range(commands):
        rpm = 1 + (i % 3000)
        if rpm == 1 and i:
            emu.received.clear()          # values repeat after 3000: keep matches unique
        msg = DriverVelocity(driver=[DriverNode(add=100, VRPM=rpm), DriverNode(add=101, VRPM=rpm)])
        sent_cmd[rpm] = time.monotonic()
        pub.publish(msg)
        nxt += period
        delay = nxt - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        if i % 3000 == 2999 or i == commands - 1:
            time.sleep(0.2)
            cmd += _match_commands(emu, sent_cmd)
            sent_cmd.clear()
    stop.set()
    pacer.join()
    time.sleep(0.3)
    with rig._lock:
        fb = [rig.recv[k] - t for k, t in sent_fb.items() if k in rig.recv]
    return {"command": summary(cmd), "feedback": summary(fb),
            "lost_commands": commands - len(cmd), "lost_feedback": len(sent_fb) - len(fb)}


def _match_commands(emu: emulator.Emulator, sent: Dict[int, float]) -> List[float]:
    """Latency of each sent RPM value: its first frame on the wire after it was published."""
    lat = []
    seen = set()
    for r in list(emu.received):
        v = r.command.left_rpm
        if v in sent and v not in seen and r.time >= sent[v]:
            seen.add(v)
            lat.append(r.time - sent[v])
    return lat


def bench_keepalive(core: harness.RosCore, workdir: str, seconds: float,
                    hog: bool) -> Dict[str, object]:
    """4: gaps between control frames with no command at all, timed by bench/meter.py in
    a process of its own (so the benchmark's threads cannot inflate them)."""
    name = "hog" if hog else "idle"
    out = os.path.join(workdir, "meter-{}.json".format(name))
    settle = 4.0
    meter = subprocess.Popen([sys.executable, os.path.join(ROOT, "bench", "meter.py"),
                              str(seconds + settle), out], stdout=subprocess.PIPE)
    path = meter.stdout.readline().decode().strip()
    node = harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", path, "115200", "1", "1"],
                         core.env(), os.path.join(workdir, "keepalive-{}.log".format(name)))
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
            for _ in range(2 if hog else 0)]
    try:
        meter.wait(seconds + settle + 30)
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


def bench_cpu(rig: Rig, rospy, pub, seconds: float, cmd_rate: float,
              fb_rate: float) -> Dict[str, float]:
    """5: CPU share of one core and RSS of the process under a given load."""
    from dgvmsg.msg import DriverNode, DriverVelocity
    stop = threading.Event()
    rss0 = rig.rss_kib()
    cpu0, t0 = rig.cpu_seconds(), time.monotonic()
    pacer = feedback_pacer(rig.emu, fb_rate, stop, {}, start_id=2 * 10 ** 8)
    i = 0
    while time.monotonic() - t0 < seconds:
        if cmd_rate > 0:
            rpm = 100 + i % 100
            pub.publish(DriverVelocity(driver=[DriverNode(add=100, VRPM=rpm),
                                               DriverNode(add=101, VRPM=rpm)]))
            i += 1
            time.sleep(1.0 / cmd_rate)
        else:
            time.sleep(0.1)
    cpu1, t1 = rig.cpu_seconds(), time.monotonic()
    stop.set()
    pacer.join()
    return {"cpu_percent": 100.0 * (cpu1 - cpu0) / (t1 - t0), "rss_start_kib": rss0,
            "rss_end_kib": rig.rss_kib()}


def bench_startup(core: harness.RosCore, workdir: str, runs: int) -> Dict[str, float]:
    """6: from `rosrun` to the first control frame on the wire."""
    times = []
    for i in range(runs):
        emu = emulator.Emulator().start()
        emu.faults.silent = True
        t0 = time.monotonic()
        proc = harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200", "1", "1"],
                             core.env(), os.path.join(workdir, "startup{}.log".format(i)))
        if emu.wait_for(lambda: len(emu.received) > 0, 30.0):
            times.append(emu.received[0].time - t0)
        harness.stop_process(proc, signal.SIGINT, timeout=15)
        emu.stop()
    return summary(times)


def run_rig(core, workdir, rospy, kind: str, commands: int, rate: float) -> Dict:
    from dgvmsg.msg import DriverVelocity, EncounterV
    rig = Rig(core, workdir)
    rig.start(kind)
    pub = rospy.Publisher("/CtrlCmd", DriverVelocity, queue_size=1, tcp_nodelay=True)

    def on_fb(m) -> None:
        t = time.monotonic()
        with rig._lock:
            rig.recv[m.cnt[0].encounter] = t

    sub = rospy.Subscriber("/DriverEncounterS", EncounterV, on_fb, queue_size=100,
                           tcp_nodelay=True)
    try:
        if not (rig.emu.wait_for(lambda: kind == "floor" or len(rig.emu.received) > 0, 30)
                and wait(lambda: pub.get_num_connections() > 0
                         and sub.get_num_connections() > 0, 30)):
            raise RuntimeError("{} did not come up; see {}".format(kind, workdir))
        time.sleep(1.0)
        rss_start = rig.rss_kib()
        out = {"latency": bench_latency(rig, rospy, pub, commands, rate)}
        out["rss_start_kib"] = rss_start
        # the floor's CPU too: what any rospy driver pays on this machine for the same load
        out["cpu_10hz_cmd_50hz_fb"] = bench_cpu(rig, rospy, pub, 30.0, 10.0, 50.0)
        out["cpu_line_rate_fb"] = bench_cpu(rig, rospy, pub, 30.0, 0.0, LINE_FPS)
        out["rss_after_kib"] = rig.rss_kib()
        return out
    finally:
        sub.unregister()
        pub.unregister()
        rig.stop()


def machine() -> str:
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "{}, {} cores, {} {}, Python {}".format(model, os.cpu_count(), platform.system(),
                                                   platform.release(), platform.python_version())


def table(r: Dict) -> List[str]:
    ms = lambda s: "p50 {:.2f} / p99 {:.2f} / max {:.2f} ms".format(  # noqa: E731
        s["p50"] * 1e3, s["p99"] * 1e3, s["max"] * 1e3)
    node, floor = r["node"], r["floor"]
    cl, cf = node["latency"]["command"], floor["latency"]["command"]
    fl, ff = node["latency"]["feedback"], floor["latency"]["feedback"]
    rows = [
        ("parse rate (1 core)", "{:,.0f} frames/s = {:,.0f}x line rate".format(
            r["parser"]["parse_fps"], r["parser"]["parse_vs_line"]),
         "line 221.5 frames/s", ">= 1000x", r["parser"]["parse_vs_line"] >= 1000),
        ("command encoder", "{:,.0f} frames/s".format(r["parser"]["encode_per_s"]), "", "", None),
        ("command latency, node", ms(cl), "floor " + ms(cf),
         "p99 <= 1.2x floor ({:.2f}x)".format(cl["p99"] / cf["p99"]), cl["p99"] <= 1.2 * cf["p99"]),
        ("feedback latency, node", ms(fl), "floor " + ms(ff),
         "p99 <= 1.2x floor ({:.2f}x)".format(fl["p99"] / ff["p99"]), fl["p99"] <= 1.2 * ff["p99"]),
        ("keepalive period, idle", ms(node["keepalive_idle"]),
         "watchdog 500 ms; meter " + str(node["keepalive_idle"]["meter_priority"]),
         "max gap <= 120 ms", node["keepalive_idle"]["max"] <= 0.120),
        ("keepalive period, CPU hog x2", ms(node["keepalive_cpu_hog"]),
         "watchdog 500 ms; meter " + str(node["keepalive_cpu_hog"]["meter_priority"]),
         "max gap <= 120 ms", node["keepalive_cpu_hog"]["max"] <= 0.120),
        ("CPU, 10 Hz cmd + 50 Hz feedback", "{:.1f} % of a core".format(
            node["cpu_10hz_cmd_50hz_fb"]["cpu_percent"]), "floor {:.1f} %".format(
            floor["cpu_10hz_cmd_50hz_fb"]["cpu_percent"]), "<= 2 %",
         node["cpu_10hz_cmd_50hz_fb"]["cpu_percent"] <= 2.0),
        ("CPU, feedback at line rate", "{:.1f} % of a core".format(
            node["cpu_line_rate_fb"]["cpu_percent"]), "floor {:.1f} % (221 frames/s)".format(
            floor["cpu_line_rate_fb"]["cpu_percent"]), "<= 8 %",
         node["cpu_line_rate_fb"]["cpu_percent"] <= 8.0),
        ("RSS start -> after the run", "{:.1f} -> {:.1f} MiB".format(
            node["rss_start_kib"] / 1024.0, node["rss_after_kib"] / 1024.0),
         "floor {:.1f} -> {:.1f} MiB".format(floor["rss_start_kib"] / 1024.0,
                                            floor["rss_after_kib"] / 1024.0),
         "growth <= 1 MiB", node["rss_after_kib"] - node["rss_start_kib"] <= 1024),
        ("start-up, rosrun -> first frame", "p50 {:.2f} s / max {:.2f} s".format(
            r["startup"]["p50"], r["startup"]["max"]), "", "", None),
    ]
    out = ["{:<34} {:<46} {:<40} {:<28} {}".format("figure", "measured", "reference", "target",
                                                   "")]
    for name, meas, ref, target, ok in rows:
        verdict = "" if ok is None else ("meets" if ok else "MISSES")
        out.append("{:<34} {:<46} {:<40} {:<28} {}".format(name, meas, ref, target, verdict))
    out.append("lost: node {} commands / {} feedback; floor {} / {}".format(
        node["latency"]["lost_commands"], node["latency"]["lost_feedback"],
        floor["latency"]["lost_commands"], floor["latency"]["lost_feedback"]))
    return out


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--commands", type=int, default=2000, help="latency samples (2000)")
    ap.add_argument("--rate", type=float, default=50.0, help="command/feedback rate (50 Hz)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench-results"))
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    workdir = os.path.join(args.out, "logs")
    os.makedirs(workdir, exist_ok=True)
    t_start = time.monotonic()
    results: Dict = {"machine": machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S")}
    print("bench: parser ...", flush=True)
    results["parser"] = bench_parser()
    core = harness.RosCore(log_dir=workdir).start()
    try:
        os.environ.update(core.env())
        import rospy
        rospy.init_node("mctrl_bench", anonymous=True, disable_signals=True)
        for kind in KINDS:
            print("bench: {} ({} commands at {:g} Hz{}) ...".format(
                kind, args.commands, args.rate,
                ", then CPU runs: ~2 min"), flush=True)
            results[kind] = run_rig(core, workdir, rospy, kind, args.commands, args.rate)
        print("bench: keepalive, 60 s idle and 60 s beside two CPU hogs ...", flush=True)
        results["node"]["keepalive_idle"] = bench_keepalive(core, workdir, 60.0, hog=False)
        results["node"]["keepalive_cpu_hog"] = bench_keepalive(core, workdir, 60.0, hog=True)
        print("bench: start-up ...", flush=True)
        results["startup"] = bench_startup(core, workdir, 5)
    finally:
        core.stop()
    results["seconds"] = time.monotonic() - t_start
    lines = table(results)
    print("\nMCtrlNode benchmark on {} ({:.0f} s)".format(results["machine"], results["seconds"]))
    print("\n".join(lines))
    stamp = time.strftime("%Y%m%d-%H%M%S")
    for name in ("bench-{}.json".format(stamp), "latest.json"):
        with open(os.path.join(args.out, name), "w") as f:
            json.dump(results, f, indent=2)
    print("\nwritten to {}".format(os.path.join(args.out, "latest.json")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
