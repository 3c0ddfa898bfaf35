"""Helpers of the ROS 2 node's tests: commanding it, recording its topics."""
from __future__ import annotations

import threading
import time
from typing import Any, List

from helpers import send_until, wait_until
from mctrl_node.sim import emulator
from ros_messages import cmd


class Recorder:
    """Every message of one topic, received by the test's client."""

    def __init__(self, rcl, msg_type: type, topic: str, qos: Any = 10) -> None:
        self.messages: List[Any] = []
        self._lock = threading.Lock()
        self._rcl = rcl
        self.sub = rcl.node.create_subscription(msg_type, topic, self._cb, qos)

    def _cb(self, msg: Any) -> None:
        with self._lock:
            self.messages.append(msg)

    def clear(self) -> None:
        with self._lock:
            self.messages.clear()

    def snapshot(self) -> List[Any]:
        with self._lock:
            return list(self.messages)

    def wait(self, count: int = 1, timeout: float = 10.0) -> List[Any]:
        assert wait_until(lambda: len(self.messages) >= count, timeout), \
            "{} of {} messages".format(len(self.messages), count)
        return self.snapshot()

    def close(self) -> None:
        self._rcl.node.destroy_subscription(self.sub)


#: How long a request waits for its answer before it goes again. A server drops its
#: answer when it has not yet discovered the client's reader (rmw_fastrtps waits the
#: writer's 100 ms max_blocking_time for that), and a loaded machine's discovery can
#: take longer than that: a client that waits on the one request then waits forever.
RESEND_S = 2.0


def answer(client, request, timeout: float = 10.0):
    """The response to ``request``, sent again each RESEND_S until one is answered: only
    for a request that does the same when it comes twice."""
    futures = []
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        futures.append(client.call_async(request))
        if wait_until(lambda: any(f.done() for f in futures),
                      min(RESEND_S, end - time.monotonic())):
            return next(f for f in futures if f.done()).result()
    raise AssertionError("no answer from {} in {} s".format(client.srv_name, timeout))


def call(rcl, srv_type, name: str, request, timeout: float = 10.0):
    """One service call as `ros2 service call` makes it, for a service that may take it
    twice: the response."""
    client = rcl.node.create_client(srv_type, name)
    try:
        assert client.wait_for_service(timeout_sec=timeout), name
        return answer(client, request, timeout)
    finally:
        rcl.node.destroy_client(client)


def command_publisher(rcl, topic: str = "/CtrlCmd"):
    from dgvmsg.msg import DriverVelocity
    from mctrl_node.ros2 import qos
    return rcl.node.create_publisher(DriverVelocity, topic, qos.COMMAND)


def reader_matched(node, pub, timeout: float = 20.0) -> bool:
    """Wait until the node's CtrlCmd reader has matched ``pub`` too: ``up`` sees only our
    writer match the reader, and until discovery has gone the other way a sample waits
    for it. An address the node ignores (no command, no timeout refreshed) comes back as
    its warning once the path is up."""
    return send_until(lambda: cmd(pub, (7, 0)), lambda: "ignoring address" in node.log(),
                      timeout, period=0.2)


def drive_until(emu: emulator.Emulator, pub, rpm: int, timeout: float = 10.0) -> float:
    """Command (rpm, rpm) every 50 ms until the wire carries it; when it first did."""
    t0 = time.monotonic()

    def hits() -> List[float]:
        return [r.time for r in emu.received_since(t0) if r.command.left_rpm == rpm]
    assert send_until(lambda: cmd(pub, (100, rpm), (101, rpm)), hits, timeout), \
        "the wire never carried {} RPM".format(rpm)
    return hits()[0]


def twist_publisher(node, stamped: bool, topic: str = "/cmd_vel"):
    """A cmd_vel publisher of either type (on a node of its own participant: DDS refuses
    two types on one topic within one)."""
    from geometry_msgs.msg import Twist, TwistStamped

    from mctrl_node.ros2 import qos
    return node.create_publisher(TwistStamped if stamped else Twist, topic, qos.COMMAND)


def send_twist(node, pub, v: float, w: float = 0.0, age: float = 0.0, zero: bool = False):
    """One cmd_vel of the publisher's type; a stamped one ``age`` s old by the test's
    clock (the node's, with wall time on both), or with a zero stamp."""
    from geometry_msgs.msg import Twist, TwistStamped
    from rclpy.duration import Duration
    if pub.msg_type is Twist:
        msg = Twist()
        twist = msg
    else:
        msg = TwistStamped()
        twist = msg.twist
        if not zero:
            msg.header.stamp = (node.get_clock().now() - Duration(seconds=age)).to_msg()
    twist.linear.x, twist.angular.z = v, w
    pub.publish(msg)


class Lifecycle:
    """A managed node's standard services, called as `ros2 lifecycle` calls them."""

    #: A label no state has: the node answers it with success false and does nothing (rcl
    #: logs one warning), which proves change_state's answers reach this client before a
    #: transition, which cannot be sent twice, is.
    PROBE = "probe"

    def __init__(self, rcl, node: str = "/MCtrlNode") -> None:
        from lifecycle_msgs.srv import ChangeState, GetState
        self._change = rcl.node.create_client(ChangeState, node + "/change_state")
        self._get = rcl.node.create_client(GetState, node + "/get_state")
        self._rcl = rcl
        assert self._change.wait_for_service(timeout_sec=20.0), "no " + node + "/change_state"
        assert not answer(self._change, self._request(self.PROBE), 20.0).success

    @staticmethod
    def _request(label: str):
        from lifecycle_msgs.srv import ChangeState
        request = ChangeState.Request()
        request.transition.label = label
        return request

    def set(self, label: str) -> bool:
        """``ros2 lifecycle set NODE label``: did the transition succeed? Sent once: a
        transition is not a request to send twice."""
        future = self._change.call_async(self._request(label))
        assert wait_until(future.done, 15.0), "no answer from " + self._change.srv_name
        return bool(future.result().success)

    def state(self) -> str:
        from lifecycle_msgs.srv import GetState
        return str(answer(self._get, GetState.Request(), 15.0).current_state.label)

    def close(self) -> None:
        self._rcl.node.destroy_client(self._change)
        self._rcl.node.destroy_client(self._get)


class Diag:
    """The latest /diagnostics status of each name."""

    def __init__(self, rcl) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        self.rec = Recorder(rcl, DiagnosticArray, "/diagnostics")

    def status(self, name: str):
        for m in reversed(self.rec.snapshot()):
            for s in m.status:
                if s.name == "MCtrlNode: " + name:
                    return s
        return None

    def level(self, name: str) -> int:
        s = self.status(name)
        return -1 if s is None else s.level[0]

    def value(self, name: str, key: str) -> str:
        s = self.status(name)
        return {} if s is None else {kv.key: kv.value for kv in s.values}.get(key)
