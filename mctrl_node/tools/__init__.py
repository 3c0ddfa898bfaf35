"""Field tools for a technician at the robot: ``mctrl-tool``. No ROS needed."""
