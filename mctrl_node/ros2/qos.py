"""The QoS of every topic (REP 2003; docs/ros2.md has the table).

Sensor and state topics are reliable, so that both reliable and best-effort
subscribers (``--qos-reliability best_effort``, SensorDataQoS) get them; KEEP_LAST
never blocks the publisher on a reader that stops. The latched topics of ROS 1 are
transient local. Commands keep the newest only, as ``queue_size=1`` on ROS 1.
"""
from __future__ import annotations

import copy

from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QosCallbackResult, QoSOverridingOptions

SENSOR_DEPTH = 10
OVERRIDES_PREFIX = "qos_overrides."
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
#: executor's wait set at every wakeup: a third of the executor's CPU per command
#: (docs/performance.md, "Measured choices").
NO_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)


def _keeps_the_reader_free(profile: QoSProfile) -> QosCallbackResult:
    """KEEP_ALL would let a subscriber that stops reading hold every sample, and at the
    history's limit block publish() in the link's reader thread: refused."""
    if profile.history == HistoryPolicy.KEEP_ALL:
        return QosCallbackResult(successful=False, reason=(
            "history keep_all is refused: a subscriber that stops reading would hold "
            "up the feedback thread; use keep_last with a depth"))
    return QosCallbackResult(successful=True)


def overridable() -> QoSOverridingOptions:
    """``qos_overrides.<topic>.publisher.{history,depth,reliability}`` for a state
    publisher (docs/ros2.md "QoS overrides"). Not for the commands (keep last 1: a deeper
    queue would deliver old commands late) nor the latched flags (a late subscriber must
    get the bumper's state)."""
    return QoSOverridingOptions.with_default_policies(callback=_keeps_the_reader_free)


def own(profile: QoSProfile) -> QoSProfile:
    """A publisher's own copy of a shared profile: rclpy writes the QoS overrides into
    the profile it is given, which would change every later publisher's."""
    return copy.copy(profile)
