"""The tour of ``sim.tour`` published on ROS 1: ``rosrun MCtrlNode mctrl-tour``."""
from __future__ import annotations

import rospy
from geometry_msgs.msg import Twist

from ..sim import tour


def main() -> int:
    rospy.init_node("mctrl_tour")
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
    start = rospy.get_time()
    rate = rospy.Rate(1.0 / tour.PERIOD)
    msg = Twist()
    while not rospy.is_shutdown():
        msg.linear.x, msg.angular.z = tour.step(rospy.get_time() - start)
        pub.publish(msg)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
    return 0
