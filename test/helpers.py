"""Helpers shared by the tests: waiting on conditions, commanding the node, reading the
emulated wire. Fixtures are in ``conftest.py``."""
from __future__ import annotations

import os
import random
import re
import signal
import sys
import threading
import time
from typing import Any, Callable, List, Optional, Tuple

import pytest

#: The repository (through the links of a workspace's package folder, as run_tests sees it).
ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
#: The long ROS-free drives (the emulator driven in real time for a minute or more by a
#: tool, or the bench run end to end) run once per machine in CI: ``make test`` and the
#: Debian 13 leg run them, the Python 3.8 leg (MCTRL_LEG=py38) leaves them; the node's
#: tests, which run on that Python, it runs all.
LONG_ROS_FREE = pytest.mark.skipif(os.environ.get("MCTRL_LEG") == "py38",
                                   reason="a long ROS-free drive: make test runs it")
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.sim import emulator  # noqa: E402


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


class NodeProcess:
    """A node started by a test (rosrun or ros2 run): its log and a clean stop."""

    def __init__(self, proc, log: str) -> None:
        self.proc = proc
        self.log_path = log

    def log(self) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as f:
            return f.read()

    def stop(self, sig: int = signal.SIGINT):
        from mctrl_node.sim import harness
        return harness.stop_process(self.proc, sig, timeout=15.0)


class Repeater:
    """Calls ``send()`` every ``period`` s from a thread of its own until the ``with``
    block ends: a commander that keeps sending, as `rostopic pub -r 10` does."""

    def __init__(self, send: Callable[[], None], period: float = 0.1) -> None:
        self._send = send
        self._period = period
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="test-repeater")

    def _run(self) -> None:
        while not self._stop.is_set():
            self._send()
            self._stop.wait(self._period)

    def __enter__(self) -> "Repeater":
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def inject_all(emu: emulator.Emulator, chunks: List[bytes], count: Callable[[], int],
               want: int) -> None:
    """Write ``chunks`` on the line 20 ms apart, wait until ``count()`` reaches ``want``,
    then 0.3 s in which a message too many would show up (the caller's diff says so)."""
    for chunk in chunks:
        emu.inject(chunk)
        time.sleep(0.02)   # pacing: a controller's bursts, 20 ms apart
    assert wait_until(lambda: count() >= want, 5.0), "{} of {} messages".format(count(), want)
    holds_for(lambda: count() <= want, 0.3)


def encounter_lines(msgs, status_field: str) -> List[str]:
    """EncounterV messages as text lines (``status_field``: DrivStatus or driv_status)."""
    return [" ".join("{}={}/{}/{}".format(e.devadd, e.encounter, getattr(e, status_field),
                                          e.header.frame_id) for e in m.cnt) for m in msgs]


def diff(expected: List[str], actual: List[str]) -> str:
    import difflib
    return "\n".join(difflib.unified_diff(expected, actual, "expected", "node", lineterm=""))


def unplug_while_driving(emu: emulator.Emulator, send: Callable[[], None]) -> float:
    """The safety table's unplug: a commander drives at 600 RPM, the adapter goes for
    1.5 s while it keeps sending, then it stops and the adapter comes back. Checks that
    the node resumes within 2 s and holds both sides at 0 (the commands it had are stale
    now); returns when the adapter came back."""
    with Repeater(send):
        assert emu.wait_for(lambda: emu.firmware.rpm[0] >= 600, 3.0)
        emu.unplug()
        time.sleep(1.5)   # pacing: the case's 1.5 s unplugged, the commander sending on
    emu.replug()
    t_back = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t_back)) > 0, 5.0)
    first = min(r.time for r in emu.received_since(t_back))
    assert first - t_back < 2.0                          # resumed within 2 s
    assert emu.wait_for(lambda: len(emu.commands_since(t_back)) >= 5, 3.0)
    assert set(sides_since(emu, t_back)) == {(0, 0)}     # until a fresh command
    return t_back


def run_demo(module: str) -> str:
    """``python -m MODULE`` (make demo / demo-ros2) to its end; checks that it drove
    every phase of its script and ended on a stop frame, and returns what it printed."""
    import subprocess
    out = subprocess.run([sys.executable, "-m", module], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert all(phase in text for phase in ("forward", "turn left on the spot", "reverse",
                                           "stop")), text
    assert "(stop)" in text and "NOT A STOP" not in text
    travelled = [int(v) for v in re.search(r"travelled LF (-?\d+) RF (-?\d+)", text).groups()]
    assert travelled[0] != 0 and travelled[1] != 0
    return text


class HeldDemo:
    """``python -m MODULE --hold`` (make sim / sim-ros2) until it says it runs; leaving
    the ``with`` block sends SIGTERM and keeps the exit status in ``status``."""

    def __init__(self, module: str, log: str) -> None:
        self.module = module
        self.log_path = log
        self.status: Optional[int] = None

    def read(self) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as f:
            return f.read()

    def __enter__(self) -> "HeldDemo":
        from mctrl_node.sim import harness
        self.proc = harness.spawn([sys.executable, "-m", self.module, "--hold"],
                                  dict(os.environ), self.log_path)
        assert wait_until(lambda: "sim: running until Ctrl-C" in self.read(), 90.0), self.read()
        return self

    def __exit__(self, *exc: object) -> None:
        os.killpg(self.proc.pid, signal.SIGTERM)
        self.status = self.proc.wait(30)


#: This run's ROS generation (one per run: test/conftest.py).
ROS2 = os.environ.get("ROS_VERSION") == "2"
#: dgvmsg/DriverNode's RPM field: VRPM on ROS 1, vrpm on ROS 2 (ROS 2 names are lower case).
RPM_FIELD = "vrpm" if ROS2 else "VRPM"


def cmd(pub, *pairs) -> None:
    """One CtrlCmd of (add, rpm) pairs, on either generation's publisher."""
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub.publish(DriverVelocity(driver=[DriverNode(**{"add": a, RPM_FIELD: v})
                                       for a, v in pairs]))


def twist(v: float, w: float):
    """A ROS 1 cmd_vel message: forward ``v`` m/s, turning ``w`` rad/s."""
    from geometry_msgs.msg import Twist
    t = Twist()
    t.linear.x, t.angular.z = v, w
    return t


def frames_since(emu: emulator.Emulator, t: float) -> List[str]:
    return [p.hexdump(c.encode()) for c in emu.commands_since(t)]


def sides_since(emu: emulator.Emulator, t: float) -> List[Tuple[int, int]]:
    return [(c.left_rpm, c.right_rpm) for c in emu.commands_since(t)]


def frames_in_window(emu: emulator.Emulator, start: float, seconds: float,
                     timeout: float = 10.0) -> List[emulator.Received]:
    """The frames the emulator read in ``[start, start + seconds)``, once it has read one
    after that. Frames read in one go share a read time (a pty tells no other), and
    frames written before a moment may be read after it: a rate is counted over a
    window, never taken from the span of the first few frames after a moment."""
    end = start + seconds
    assert emu.wait_for(lambda: bool(emu.received) and emu.received[-1].time >= end,
                        timeout + max(0.0, end - time.monotonic()))
    return [r for r in emu.received_since(start) if r.time < end]


def subscribers(pub) -> int:
    """How many subscribers a publisher of either generation has."""
    return pub.get_subscription_count() if ROS2 else pub.get_num_connections()


def up(node, emu: emulator.Emulator, pub=None, timeout: float = 20.0) -> None:
    """Wait until the node writes to the port and logs that it runs (and, given a
    publisher, until the node's subscription has matched it)."""
    assert emu.wait_for(lambda: len(emu.received) > 0, timeout), node.log()
    assert wait_until(lambda: "keepalive" in node.log(), timeout), node.log()
    if pub is not None:
        # rospy counts the connection once our header is written: what we publish from
        # then on waits in the socket behind it until the node has read it, none is lost.
        # rclpy counts our writer's match only: ros2_helpers.reader_matched waits for both
        assert wait_until(lambda: subscribers(pub) > 0, timeout), node.log()




def node_rss_kib(pid: int) -> int:
    with open("/proc/{}/status".format(pid)) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def seeded_stream(seed: int = 20261213, frames: int = 1000,
                  size: int = 2 * 1024 * 1024) -> Tuple[bytes, List[p.Feedback]]:
    """``size`` bytes of seeded random garbage with ``frames`` valid frames at random places."""
    rng = random.Random(seed)
    fbs = [p.make_feedback([rng.getrandbits(32) for _ in range(4)], soc=rng.randrange(101),
                           comm1=rng.randrange(32), temperature=rng.randrange(-40, 80))
           for _ in range(frames)]
    garbage = size - frames * p.FEEDBACK_LEN
    cuts = sorted(rng.randrange(garbage + 1) for _ in range(frames))
    noise = rng.randbytes(garbage) if hasattr(rng, "randbytes") else \
        bytes(rng.getrandbits(8) for _ in range(garbage))
    parts, last = [], 0
    for cut, fb in zip(cuts, fbs):
        parts += [noise[last:cut], p.encode_feedback(fb)]
        last = cut
    parts.append(noise[last:])
    return b"".join(parts), fbs


class StalledSubscriber:
    """A TCPROS subscriber that connects to ``topic``'s publisher and then never reads,
    as a paused ``rostopic echo /odom | less`` does. Its receive buffer is small; on
    loopback the publisher's socket still takes about 2 MB before it is full."""

    def __init__(self, master_uri: str, topic: str, msg_class: Any, rcvbuf: int = 4096) -> None:
        import socket
        import struct
        import xmlrpc.client
        caller = "/stalled_subscriber"
        master: Any = xmlrpc.client.ServerProxy(master_uri)
        _, _, state = master.getSystemState(caller)
        node = next(nodes[0] for name, nodes in state[0] if name == topic)
        _, _, node_uri = master.lookupNode(caller, node)
        publisher: Any = xmlrpc.client.ServerProxy(node_uri)
        _, _, proto = publisher.requestTopic(caller, topic, [["TCPROS"]])
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.sock.connect((proto[1], proto[2]))
        fields = [b"callerid=" + caller.encode(), b"topic=" + topic.encode(),
                  b"md5sum=" + msg_class._md5sum.encode(), b"type=" + msg_class._type.encode()]
        body = b"".join(struct.pack("<I", len(f)) + f for f in fields)
        self.sock.sendall(struct.pack("<I", len(body)) + body)
        size = struct.unpack("<I", self._read(4))[0]
        self.header = self._read(size)      # the publisher's answer; nothing more is read

    def _read(self, n: int) -> bytes:
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError("the publisher closed the connection")
            data += chunk
        return data

    def close(self) -> None:
        self.sock.close()


def matched_both_ways(emu: emulator.Emulator, count: Callable[[], int],
                      timeout: float = 10.0) -> int:
    """Inject a valid feedback frame every 0.1 s until the node's message about it
    reaches this test's subscriber (``count()`` rises), then until no more arrive. The
    two ends learn of each other apart: a subscriber that counts the node's publisher
    (DDS matching, a rospy connection) may not be counted by it yet, and the node
    publishes nothing to nobody. How many frames it took."""
    n0, sent = count(), []
    frame = p.encode_feedback(p.make_feedback())

    def send() -> None:
        emu.inject(frame)
        sent.append(frame)
    assert send_until(send, lambda: count() > n0, timeout, period=0.1), "no message came"
    settled(count)                       # the last probe's message, if it is on its way
    return len(sent)


def settled(count: Callable[[], int], quiet: float = 0.3, timeout: float = 5.0) -> None:
    """Wait until ``count()`` has not changed for ``quiet`` s."""
    end = time.monotonic() + timeout
    last = count()
    while not holds_for(lambda: count() == last, quiet):
        assert time.monotonic() < end, "still changing after {} s".format(timeout)
        last = count()


class Technician:
    """``mctrl-tool`` run as a person at the robot would: each question (a line ending
    in ``]: ``) answered by ``answer(question)`` from what the emulated chassis truly
    did. ``transcript`` is everything the tool printed."""

    def __init__(self, args: List[str], answer: Callable[[str], Optional[str]]) -> None:
        import subprocess
        self.answer = answer
        self.questions: List[str] = []
        self.transcript = ""
        self.proc = subprocess.Popen(
            [sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool")] + args,
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            text=True, bufsize=0, start_new_session=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None and self.proc.stdin is not None
        line = ""
        while True:
            ch = self.proc.stdout.read(1)
            if not ch:
                return
            self.transcript += ch
            line = "" if ch == "\n" else line + ch
            if line.endswith("]: "):
                self.questions.append(line)
                reply = self.answer(line)
                if reply is None:               # hang up: EOF on the tool's stdin
                    self.proc.stdin.close()
                    continue
                try:
                    self.proc.stdin.write(reply + "\n")
                    self.proc.stdin.flush()
                except (BrokenPipeError, ValueError):
                    return

    def wait(self, timeout: float = 120.0) -> int:
        code = self.proc.wait(timeout)
        self._reader.join(5.0)
        return code

    def signal(self, sig: int) -> None:
        self.proc.send_signal(sig)


def start_pose_answers(emu: emulator.Emulator) -> Callable[[str], Optional[str]]:
    """Answers to calibrate's questions from the emulated chassis' true pose, each
    relative to where the robot stood when the step (or square) began."""
    import math
    start = [emu.firmware.pose]

    def answer(question: str) -> Optional[str]:
        pose, s = emu.firmware.pose, start[0]
        dx, dy = pose.x - s.x, pose.y - s.y
        if "[yes/no]" in question:
            return "yes"
        if "x [m]" in question:
            return "{:.4f}".format(dx * math.cos(s.theta) + dy * math.sin(s.theta))
        start[0] = pose
        if "y [m]" in question:
            return "{:.4f}".format(-dx * math.sin(s.theta) + dy * math.cos(s.theta))
        if "[deg]" in question:
            return "{:.3f}".format(math.degrees(pose.theta - s.theta))
        return "{:.4f}".format(math.hypot(dx, dy))
    return answer


def emulated_causes(emu: emulator.Emulator) -> List[Tuple[str, Callable[[], object],
                                                          Callable[[], object]]]:
    """Each reason the emulated controller can give (``motion`` keys, in their order),
    with how to cause it and how to cure it: RC, motor driver RF, the bumpers, silence,
    the cable."""
    from mctrl_node.core import motion
    from mctrl_node.core import protocol as p
    fw, faults = emu.firmware, emu.faults
    return [
        (motion.RC_OVERRIDE, lambda: fw.set_rc(True), lambda: fw.set_rc(False)),
        (motion.DRIVER_FAULT, lambda: fw.set_reported(comm1=p.COMM1_DRIVER_BITS[1]),
         lambda: fw.set_reported(comm1=0)),
        (motion.BUMPER_FRONT, lambda: fw.set_reported(obstacle=p.OBST_FRONT),
         lambda: fw.set_reported(obstacle=0)),
        (motion.BUMPER_REAR, lambda: fw.set_reported(obstacle=p.OBST_REAR),
         lambda: fw.set_reported(obstacle=0)),
        (motion.NO_FEEDBACK, lambda: setattr(faults, "silent", True),
         lambda: setattr(faults, "silent", False)),
        (motion.NO_LINK, emu.unplug, emu.replug),
    ]
