"""The QoS of every topic (REP 2003; docs/ros2.md has the table).

Sensor and state topics are reliable, so that both reliable and best-effort
subscribers (``--qos-reliability best_effort``, SensorDataQoS) get them; KEEP_LAST
never blocks the publisher on a reader that stops. The latched topics of ROS 1 are
transient local. Commands keep the newest only, as ``queue_size=1`` on ROS 1.
"""
from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

SENSOR_DEPTH = 10
TF_DEPTH = 100          # what tf2_ros's TransformBroadcaster uses

STATE = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SENSOR_DEPTH,
                   reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.VOLATILE)
TF = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=TF_DEPTH,
                reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
COMMAND = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)

#: Publishers without rclpy's default event handler (a warning when a subscriber asks for
#: an incompatible QoS; the subscriber's side warns too). Each handler joins the
#: executor's wait set at every wakeup: with the node's 14 publishers, 494 -> 306 us of
#: CPU per command (bench: the executor thread's share per command).
NO_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)
