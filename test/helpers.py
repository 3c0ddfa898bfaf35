"""Helpers shared by the tests: waiting on conditions, commanding the node, reading the
emulated wire. Fixtures are in ``conftest.py``."""
from __future__ import annotations

import os
import random
import sys
import time
from typing import Callable, List, Tuple

#: The repository (through the links of a workspace's package folder, as run_tests sees it).
ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from mctrl_node.core import protocol as p  # noqa: E402
from mctrl_node.sim import emulator  # noqa: E402


def wait_until(predicate: Callable[[], bool], timeout: float = 5.0, step: float = 0.01) -> bool:
    """Poll ``predicate`` until it holds or ``timeout`` passes."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


def cmd(pub, *pairs) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub.publish(DriverVelocity(driver=[DriverNode(add=a, VRPM=v) for a, v in pairs]))


def frames_since(emu: emulator.Emulator, t: float) -> List[str]:
    return [p.hexdump(c.encode()) for c in emu.commands_since(t)]


def sides_since(emu: emulator.Emulator, t: float) -> List[Tuple[int, int]]:
    return [(c.left_rpm, c.right_rpm) for c in emu.commands_since(t)]


def up(node, emu: emulator.Emulator, pub=None, timeout: float = 20.0) -> None:
    """Wait until the node writes to the port and has subscribed (and, given a publisher,
    until it is connected to the node)."""
    assert emu.wait_for(lambda: len(emu.received) > 0, timeout), node.log()
    assert wait_until(lambda: "keepalive" in node.log(), timeout), node.log()
    if pub is not None:
        assert wait_until(lambda: pub.get_num_connections() > 0, timeout), node.log()
        time.sleep(0.2)  # the connection's header exchange finishes after the count rises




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

    def __init__(self, master_uri: str, topic: str, msg_class: type, rcvbuf: int = 4096) -> None:
        import socket
        import struct
        import xmlrpc.client
        caller = "/stalled_subscriber"
        master = xmlrpc.client.ServerProxy(master_uri)
        _, _, state = master.getSystemState(caller)
        node = next(nodes[0] for name, nodes in state[0] if name == topic)
        _, _, node_uri = master.lookupNode(caller, node)
        _, _, proto = xmlrpc.client.ServerProxy(node_uri).requestTopic(caller, topic,
                                                                       [["TCPROS"]])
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
