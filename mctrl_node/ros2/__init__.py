"""The ROS 2 (rclpy) node: what is rclpy's and nothing else, on ``common.node.NodeCore``."""
