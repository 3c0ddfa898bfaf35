"""Commands and messages of either ROS generation, as the tests build and compare them,
and a subscriber that never reads."""
from __future__ import annotations

from typing import Any, List

from helpers import ROS2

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


def encounter_lines(msgs, status_field: str) -> List[str]:
    """EncounterV messages as text lines (``status_field``: DrivStatus or driv_status)."""
    return [" ".join("{}={}/{}/{}".format(e.devadd, e.encounter, getattr(e, status_field),
                                          e.header.frame_id) for e in m.cnt) for m in msgs]


def diff(expected: List[str], actual: List[str]) -> str:
    import difflib
    return "\n".join(difflib.unified_diff(expected, actual, "expected", "node", lineterm=""))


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
