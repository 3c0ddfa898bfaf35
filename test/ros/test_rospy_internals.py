"""rospy's internals the ROS 1 node relies on
(docs/development.md, "Internals we rely on"): if an upgrade removes one, this fails
with its name and the module that needs it."""
from __future__ import annotations

import inspect

DOC = "(docs/development.md, Internals we rely on)"


def gone(name: str, user: str, why: str) -> str:
    return "{} is gone: {} needs it for {} {}".format(name, user, why, DOC)


def test_the_publisher_internals_direct_publishing_uses(rosclient) -> None:
    from std_msgs.msg import String
    pub = rosclient.Publisher("/mctrl_internals_probe", String, queue_size=1)
    try:
        impl = getattr(pub, "impl", None)
        why = gone("rospy Publisher.impl.{}", "mctrl_node/ros/publish.py",
                   "writing from the reader's thread")
        assert impl is not None, why.format("(impl)")
        assert isinstance(getattr(impl, "connections", None), list), why.format("connections")
        for name in ("acquire", "release", "publish"):
            assert callable(getattr(impl, name, None)), why.format(name)
        assert "connection_override" in inspect.signature(impl.publish).parameters, \
            why.format("publish(connection_override=)")
    finally:
        pub.unregister()


def test_a_tcpros_connection_has_its_socket() -> None:
    from rospy.impl.tcpros_base import TCPROSTransport
    source = inspect.getsource(TCPROSTransport.__init__)
    assert "self.socket" in source, gone("TCPROSTransport.socket", "mctrl_node/ros/publish.py",
                                         "asking a subscriber's socket whether it is full")


def test_the_registration_internals_the_master_watch_uses() -> None:
    import rospy.core
    from rospy.impl import registration
    why = "re-registering after a roscore restart"
    user = "mctrl_node/ros/master_watch.py"
    tm, sm = registration.get_topic_manager(), registration.get_service_manager()
    for obj, name in ((tm, "get_publications"), (tm, "get_subscriptions"),
                      (sm, "get_services")):
        assert callable(getattr(obj, name, None)), gone("rospy registration " + name, user, why)
    assert hasattr(registration.get_registration_listeners(), "listeners"), \
        gone("rospy registration listeners", user, why)
    assert callable(getattr(registration.RegManager, "publisher_update", None)), \
        gone("rospy RegManager.publisher_update", user, why)
    assert callable(getattr(rospy.core, "get_node_uri", None)), \
        gone("rospy.core.get_node_uri", user, why)


def test_rospy_sends_what_serialize_writes_and_leaves_a_headerless_message_alone() -> None:
    import io
    import struct

    from rospy.msg import serialize_message

    from mctrl_node.common.packed import Prebuilt
    buff = io.BytesIO()
    serialize_message(buff, 7, Prebuilt(b"\x01\x02\x03"))
    assert buff.getvalue() == struct.pack("<I", 3) + b"\x01\x02\x03", (
        "rospy.msg.serialize_message no longer writes what a message's serialize() writes "
        "(or touches a message without _has_header): mctrl_node/ros/state.py publishes "
        "the per-frame messages serialized once (common/packed.py) {}".format(DOC))
