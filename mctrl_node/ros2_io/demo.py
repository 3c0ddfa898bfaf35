"""``make demo-ros2`` / ``make sim-ros2``: the demo of ``make demo`` on ROS 2.

The emulator on a pty, the node as ``ros2 run MCtrlNode MCtrlNode <tty> 115200 1 1``
starts it (with config/mctrl.ros2.yaml), and the same scripted drive over CtrlCmd from
an rclpy client, on this machine's own DDS domain (dev/ros2env sets it).
"""
from __future__ import annotations

import os
import sys
import threading
from typing import Any, List, Optional

from ..core import chassis
from ..core.settings import NODE_NAME
from ..sim import demo

PACKAGE = NODE_NAME


def params_file() -> str:
    """config/mctrl.ros2.yaml of the installed package, else of this clone."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
        return os.path.join(get_package_share_directory(PACKAGE), "config", "mctrl.ros2.yaml")
    except (ImportError, PackageNotFoundError):
        return os.path.join(demo.SOURCE_TREE, "config", "mctrl.ros2.yaml")


class Ros2:
    """The demo's ROS 2 side: no master; the node from PATH, an rclpy client."""

    name = "demo-ros2"

    def __init__(self, workdir: str) -> None:
        self.workdir = workdir
        self.pub: Any = None          # an rclpy publisher, once the client is up
        self._executor: Any = None
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        print("{}: ROS 2 {} on DDS domain {}, discovery {}".format(
            self.name, os.environ.get("ROS_DISTRO", "?"), os.environ.get("ROS_DOMAIN_ID", "0"),
            os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET")), flush=True)

    def node_command(self, tty: str) -> List[str]:
        return ["MCtrlNode", tty, "115200", "1", "1", "--ros-args", "--params-file",
                params_file()]

    def env(self) -> dict:
        return dict(os.environ)

    def client(self) -> demo.Monitor:
        import rclpy
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor

        from dgvmsg.msg import EncounterV

        from ..ros2.qos import COMMAND, STATE
        rclpy.init()
        node = rclpy.create_node("mctrl_demo")
        from dgvmsg.msg import DriverVelocity
        self.pub = node.create_publisher(DriverVelocity, "/CtrlCmd", COMMAND)
        mon = demo.Monitor()
        node.create_subscription(EncounterV, "/DriverEncounterS", mon.on_encounters, STATE)
        node.create_subscription(Odometry, "/odom", mon.on_odom, STATE)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(node)
        self._thread = threading.Thread(target=self._executor.spin, name="demo-executor",
                                        daemon=True)
        self._thread.start()
        return mon

    def connected(self) -> bool:
        return self.pub is not None and self.pub.get_subscription_count() > 0

    def send(self, left: int, right: int) -> None:
        from dgvmsg.msg import DriverNode, DriverVelocity
        self.pub.publish(DriverVelocity(driver=[DriverNode(add=chassis.ADDR_LEFT, vrpm=left),
                                                DriverNode(add=chassis.ADDR_RIGHT, vrpm=right)]))

    def hold_hint(self) -> str:
        return ("  export ROS_DOMAIN_ID={} ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST\n"
                "  (with ROS 2 installed) ros2 topic echo /DriverEncounterS\n"
                "  ros2 topic pub -r 10 /CtrlCmd dgvmsg/msg/DriverVelocity "
                "\"{{driver: [{{add: 100, vrpm: 100}}, {{add: 101, vrpm: 100}}]}}\"\n"
                "  (here: bash dev/ros2env python3 ... with rclpy)\n").format(
                    os.environ.get("ROS_DOMAIN_ID", "0"))

    def stop(self) -> None:
        if self._executor is not None:
            import rclpy
            self._executor.shutdown(timeout_sec=5.0)
            if self._thread is not None:
                self._thread.join(5.0)
            if rclpy.ok():
                rclpy.shutdown()


def main(argv: Optional[List[str]] = None) -> int:
    return demo.main(argv, Ros2, __doc__, "sim-ros2")


if __name__ == "__main__":
    sys.exit(main())
