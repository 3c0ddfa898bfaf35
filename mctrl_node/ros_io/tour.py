"""The tour of ``sim.tour`` published on ROS 1: ``rosrun MCtrlNode mctrl-tour``."""
from __future__ import annotations

import sys

from ..sim import tour


def main() -> int:
    if tour.wants_help(sys.argv):
        print(tour.USAGE.format("rosrun", tour.SIDE))
        return 0
    import rospy
    from geometry_msgs.msg import Twist
    rospy.init_node("mctrl_tour")
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
    clock = tour.Clock()
    rate = rospy.Rate(1.0 / tour.PERIOD)
    msg = Twist()
    while not rospy.is_shutdown():
        t = clock.elapsed(rospy.get_time(), pub.get_num_connections() > 0)
        if t is not None:
            msg.linear.x, msg.angular.z = tour.step(t)
            pub.publish(msg)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
    return 0
