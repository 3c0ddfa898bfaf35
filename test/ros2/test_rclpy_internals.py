"""rclpy's internals the ROS 2 node relies on (docs/development.md, "Internals we rely
on"): if an upgrade removes one, this fails with its name and the module that needs it."""
from __future__ import annotations

DOC = "(docs/development.md, Internals we rely on)"


def test_rcl_errors_are_where_the_node_catches_them() -> None:
    from rclpy.impl.implementation_singleton import rclpy_implementation as impl
    for name in ("RCLError", "UnknownROSArgsError"):
        assert isinstance(getattr(impl, name, None), type), (
            "rclpy_implementation.{} is gone: mctrl_node/ros2/startup.py catches it to say a bad "
            "ROS argument in one line {}".format(name, DOC))


def test_qos_overrides_are_where_the_node_takes_them() -> None:
    from rclpy import qos_overriding_options as qoo
    for name in ("QoSOverridingOptions", "QosCallbackResult", "InvalidQosOverridesError"):
        assert hasattr(qoo, name), (
            "rclpy.qos_overriding_options.{} is gone: mctrl_node/ros2/qos.py and node.py use "
            "it for the state publishers' QoS overrides {}".format(name, DOC))


def test_a_publisher_takes_serialized_bytes_and_rmw_errors_are_named() -> None:
    import inspect

    from rclpy.impl.implementation_singleton import rclpy_implementation as impl
    from rclpy.publisher import Publisher
    assert "publish_raw" in inspect.getsource(Publisher.publish), (
        "rclpy's Publisher.publish no longer takes bytes: mctrl_node/common/state.py "
        "publishes the per-frame messages serialized (common/packed.py) {}".format(DOC))
    assert isinstance(getattr(impl, "RMWError", None), type), (
        "rclpy_implementation.RMWError is gone: mctrl_node/ros2/state.py catches it to cut "
        "a serialized message to its end {}".format(DOC))
