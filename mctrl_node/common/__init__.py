"""What both ROS generations' nodes share, written once: the command intake, the
diagnostic statuses and their schedule, and the feedback -> message field mapping.

Imports no ROS package: it works on message objects and classes it is handed, whose
field names ROS 1 and ROS 2 share (``sensor_msgs/BatteryState`` is the same on both).
"""
