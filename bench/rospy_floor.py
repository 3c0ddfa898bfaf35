#!/usr/bin/env python3
"""The lean rospy floor: the least a safe rospy driver does, for the benchmark to compare.

``rospy_floor.py PORT``: subscribe /CtrlCmd and write the frame at once, repeat it at 10 Hz,
read and parse the port (bench/floor_io.py) and publish /DriverEncounterS, odom and the
odom -> base_link transform on /tf. bench/roscpp_floor.cpp is the same in C++,
bench/rclpy_floor.py on rclpy.
"""
from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rospy  # noqa: E402
from floor_io import Lean, Odometer, encounters, odometry  # noqa: E402
from geometry_msgs.msg import TransformStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402
from mctrl_node.core import protocol  # noqa: E402


def main() -> int:
    port = rospy.myargv(sys.argv)[1]
    rospy.init_node("MCtrlNode")
    pub = rospy.Publisher("DriverEncounterS", EncounterV, queue_size=50)
    odom_pub = rospy.Publisher("odom", Odometry, queue_size=50)
    tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=100)
    odometer = Odometer()

    def publish(fb: protocol.Feedback) -> None:
        now = rospy.Time.now()
        pub.publish(encounters(EncounterV, Encounter, fb, now, "DrivStatus"))
        twist = odometer.step(fb, now.to_sec())
        odom, tf = odometry((Odometry, TransformStamped, TFMessage), odometer.pose, twist, now)
        odom_pub.publish(odom)
        tf_pub.publish(tf)

    lean = Lean(port, publish)
    rospy.Subscriber("CtrlCmd", DriverVelocity,
                     lambda m: lean.command((d.add, d.VRPM) for d in m.driver),
                     queue_size=1, tcp_nodelay=True)
    lean.start()
    rospy.loginfo("floor ready on %s", port)
    rospy.spin()
    lean.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
