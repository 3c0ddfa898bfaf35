"""The ROS 1 (rospy) node: what is rospy's and nothing else, on ``common.node.NodeCore``."""
