"""The emulated controller and the harness around it: test and demo equipment. No ROS:
the private roscore is a process it starts, the ROS side of the demo is ``ros_io``'s
or ``ros2_io``'s."""
