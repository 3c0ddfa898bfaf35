"""MCtrlNode: a ROS 1 and ROS 2 driver for the FourDriver four-wheel skid-steer chassis
(STM32F407 controller on a serial port), with its emulator and field tools.

One subpackage a role (docs/development.md, "The tree"):

- ``core``: the driver without ROS: wire protocol, serial link, commands and keepalive,
  kinematics and odometry, health and motion reasons, parameters, chassis facts.
- ``common``: what both nodes share, ROS-free: ``NodeCore`` and the parts it is made of.
- ``ros``, ``ros2``: the node on rospy and on rclpy, only what is each ROS's.
- ``ros_io``, ``ros2_io``: what lets the tools and the emulator speak each ROS.
- ``sim``: the emulated controller (``mctrl-sim``), the demo, the private roscore.
- ``tools``: the field tools (``mctrl-tool``), no ROS needed.
"""
