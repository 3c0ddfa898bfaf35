"""What lets the field tools and the emulator speak ROS 1 (rospy), beside the node: the
pose reference of ``calibrate``, the emulator's true pose, the tour, the demo's side."""
