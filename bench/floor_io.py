"""What both lean floors (rospy_floor.py, rclpy_floor.py) do besides ROS: write a
command's frame at once, repeat the latest at 10 Hz, read the port with one select and
one ``os.read`` per burst and parse it, and dead-reckon odometry from the counts. No
timeout, no checks, no covariance, no extras."""
from __future__ import annotations

import os
import select
import threading
from typing import Any, Callable, Iterable, Tuple

import serial

from mctrl_node.common import messages
from mctrl_node.core import chassis, kinematics, protocol

KEEPALIVE = 1.0 / chassis.KEEPALIVE_RATE


def encounters(vec_cls: type, enc_cls: type, fb: protocol.Feedback, stamp: Any,
               status_field: str) -> Any:
    """A new EncounterV of ``fb`` (``status_field``: DrivStatus on ROS 1, driv_status)."""
    out = vec_cls()
    for addr, count, down in zip(chassis.WHEEL_ADDRS, fb.encoders, fb.driver_lost):
        e = enc_cls()
        e.header.stamp = e.now = stamp
        e.devadd, e.encounter = addr, count
        setattr(e, status_field, int(down))
        out.cnt.append(e)
    return out


class Odometer:
    """The pose and velocity of the counts: each side's mean travel, the midpoint step."""

    def __init__(self) -> None:
        self.pose = (0.0, 0.0, 0.0)
        self._last: Any = None        # (time, left count, right count)

    def step(self, fb: protocol.Feedback, t: float) -> Tuple[float, float]:
        """Advance the pose to frame ``fb`` read at ``t``; (v m/s, w rad/s) since the last."""
        lf, rf, lb, rb = fb.encoders
        now = (t, (lf + lb) / 2.0, (rf + rb) / 2.0)
        last, self._last = self._last, now
        if last is None or t <= last[0]:
            return 0.0, 0.0
        m = chassis.MM_PER_COUNT / 1000.0
        x, y, th, ds, dth, _ = kinematics.midpoint_step(
            *self.pose, (now[1] - last[1]) * m, (now[2] - last[2]) * m, chassis.WHEEL_SEPARATION)
        self.pose = (x, y, th)
        return ds / (t - last[0]), dth / (t - last[0])


def odometry(types: Tuple[type, type, type], pose: Tuple[float, float, float],
             twist: Tuple[float, float], stamp: Any) -> Tuple[Any, Any]:
    """New nav_msgs/Odometry and tf2_msgs/TFMessage of the pose and twist; ``types``,
    this ROS's (Odometry, TransformStamped, TFMessage)."""
    odom_cls, transform_cls, tf_cls = types
    x, y, th = pose
    z, w = messages.yaw_quaternion(th)
    odom, t = odom_cls(), transform_cls()
    odom.header.stamp = t.header.stamp = stamp
    odom.header.frame_id = t.header.frame_id = "odom"
    odom.child_frame_id = t.child_frame_id = "base_link"
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    p.x, p.y, q.z, q.w = x, y, z, w
    odom.twist.twist.linear.x, odom.twist.twist.angular.z = twist
    tr, r = t.transform.translation, t.transform.rotation
    tr.x, tr.y, r.z, r.w = x, y, z, w
    return odom, tf_cls(transforms=[t])


class Lean:
    """The port and two threads, ``floor-keepalive`` and ``floor-reader``, which hand
    each frame to ``publish``; ``stop()`` ends them."""

    def __init__(self, port: str, publish: Callable[[protocol.Feedback], None]) -> None:
        self.ser = serial.Serial(port, protocol.BAUD_DEFAULT, timeout=0, write_timeout=0.2)
        self._publish = publish
        self._lock = threading.Lock()
        self._latest = protocol.stop_frame()
        self._stop = threading.Event()

    def send(self, frame: bytes) -> None:
        with self._lock:
            self._latest = frame
            os.write(self.ser.fd, frame)

    def command(self, entries: Iterable[Tuple[int, int]]) -> None:
        """(address, RPM) pairs of one CtrlCmd: the frame for the two sides, at once."""
        left = right = 0
        for add, rpm in entries:
            if add == chassis.ADDR_LEFT:
                left = rpm
            elif add == chassis.ADDR_RIGHT:
                right = rpm
        self.send(protocol.encode_command(left, right))

    def start(self) -> None:
        for name, target in (("floor-keepalive", self._keepalive), ("floor-reader", self._reader)):
            threading.Thread(target=target, name=name, daemon=True).start()

    def stop(self) -> None:
        self._stop.set()

    def _keepalive(self) -> None:
        while not self._stop.wait(KEEPALIVE):
            self.send(self._latest)

    def _reader(self) -> None:
        parser = protocol.FeedbackParser()
        fd = self.ser.fd
        while not self._stop.is_set():
            ready, _, _ = select.select([fd], [], [], 0.5)
            if ready:
                for fb in parser.feed(os.read(fd, 4096)):
                    self._publish(fb)
