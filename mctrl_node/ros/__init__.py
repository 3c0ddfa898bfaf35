"""The MCtrlNode ROS node: binds the core to topics, services and diagnostics."""
