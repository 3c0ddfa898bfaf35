"""The driver core: everything that runs on the robot and needs no ROS."""
