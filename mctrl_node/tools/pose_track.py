"""A reference pose read from messages of either ROS generation: nav_msgs/Odometry or
geometry_msgs/PoseStamped, its yaw unwrapped (turns in place count whole). No ROS here:
each generation's ``reference`` module subscribes and feeds it."""
from __future__ import annotations

import math
import threading
from typing import Any, Optional, Tuple

from ..core.kinematics import wrap

#: Message types a reference topic may carry (ROS 1 names; ROS 2 adds ``msg/``).
TYPES = ("nav_msgs/Odometry", "geometry_msgs/PoseStamped")
#: How long to wait for a reference's first message (s).
FIRST = 5.0


class PoseTrack:
    """The latest reference pose (x, y, unwrapped yaw), filled from a subscriber's thread."""

    def __init__(self, topic: str) -> None:
        self.topic = topic
        self._lock = threading.Lock()
        self._pose: Optional[Tuple[float, float, float]] = None
        self._got = threading.Event()

    def feed(self, msg: Any) -> None:
        pose = msg.pose.pose if hasattr(msg.pose, "pose") else msg.pose
        q = pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        with self._lock:
            if self._pose is not None:
                turn = yaw - self._pose[2]
                yaw = self._pose[2] + wrap(turn)
            self._pose = (pose.position.x, pose.position.y, yaw)
        self._got.set()

    def __call__(self) -> Tuple[float, float, float]:
        """The latest pose; RuntimeError if none came within ``FIRST`` seconds."""
        if not self._got.wait(FIRST):
            raise RuntimeError("no pose on {} in {:.0f} s: is the reference publishing "
                               "({})?".format(self.topic, FIRST, " or ".join(TYPES)))
        with self._lock:
            assert self._pose is not None
            return self._pose
