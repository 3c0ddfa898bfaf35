"""The emulated controller and the harness around it: test and demo equipment, no ROS
except in the private roscore harness and the demo."""
