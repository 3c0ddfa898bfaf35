"""MCtrlNode: ROS 1 driver for the FourDriver four-wheel skid-steer chassis (F407 controller).

Four roles, one subpackage each:

- ``core``: the driver without ROS: wire protocol, serial link, commands and keepalive,
  kinematics and odometry, parameters, chassis facts. Nothing here imports rospy.
- ``ros``: the ``MCtrlNode`` node: start-up, state publishers, diagnostics, master watch.
- ``sim``: the emulated controller (``mctrl-sim``), the private roscore and ``make demo``.
- ``tools``: the field tools (``mctrl-tool``), no ROS needed.
"""
