"""The ROS 2 (rclpy) node: what is rclpy and nothing else, on the same core as ``ros``."""
