"""What the ROS 1 node's tests share: topic recorders, a commander, the master's graph."""
from __future__ import annotations

import math
import subprocess
import threading
import time
from typing import Any, Dict, List, Optional, Tuple

from mctrl_node.core import kinematics
from ros_messages import twist

GEO = kinematics.Geometry()


class Latest:
    """Subscribes a topic and keeps every message (bounded) for assertions."""

    def __init__(self, rospy, topic: str, cls) -> None:
        self.msgs: List = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, m) -> None:
        with self._lock:
            self.msgs.append(m)
            del self.msgs[:-500]

    @property
    def last(self):
        with self._lock:
            return self.msgs[-1] if self.msgs else None

    def clear(self) -> None:
        with self._lock:
            self.msgs.clear()

    def close(self) -> None:
        self.sub.unregister()


def drive_for(pub, v: float, w: float, seconds: float, rate: float = 20.0) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        pub.publish(twist(v, w))
        time.sleep(1.0 / rate)   # pacing: a commander at ``rate`` Hz


def yaw(q) -> float:
    return 2.0 * math.atan2(q.z, q.w)


def angle_diff(a: float, b: float) -> float:
    return math.atan2(math.sin(a - b), math.cos(a - b))


PUBLISHERS, SUBSCRIBERS = 0, 1


def graph(roscore, topic: str, kind: int) -> List[str]:
    """The nodes the master lists as publishers or subscribers of ``topic``."""
    import xmlrpc.client
    master: Any = xmlrpc.client.ServerProxy(roscore.uri)
    state = master.getSystemState("/mctrl_test")[2]
    return [n for name, nodes in state[kind] if name == topic for n in nodes]


def xmlrpc_delete(roscore) -> None:
    import xmlrpc.client
    xmlrpc.client.ServerProxy(roscore.uri).deleteParam("/mctrl_test", "/MCtrlNode")


def call(roscore, service: str, *args: str) -> str:
    out = subprocess.run(["rosservice", "call", service] + list(args), env=roscore.env(),
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    return out.stdout


class Diag:
    def __init__(self, rosclient) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        self.latest: Dict[str, Tuple[float, Any]] = {}
        self._lock = threading.Lock()
        self.sub = rosclient.Subscriber("/diagnostics", DiagnosticArray, self._cb, queue_size=50)

    def _cb(self, m) -> None:
        with self._lock:
            for s in m.status:
                self.latest[s.name] = (time.monotonic(), s)

    def status(self, name: str):
        with self._lock:
            item = self.latest.get("MCtrlNode: " + name)
        return None if item is None else item[1]

    def level(self, name: str) -> Optional[int]:
        s = self.status(name)
        return None if s is None else s.level

    def value(self, name: str, key: str) -> Optional[str]:
        s = self.status(name)
        return None if s is None else {kv.key: kv.value for kv in s.values}.get(key)
