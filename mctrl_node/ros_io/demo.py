"""``make demo`` / ``make sim``: the ROS 1 node driving an emulated controller.

Starts a private roscore on a free loopback port, the emulator on a pty, and the node
exactly as the vendor documents it (``rosrun MCtrlNode MCtrlNode <tty> 115200 1 1``),
then drives a short script over ``/CtrlCmd`` while printing a live table (``sim.demo``
runs it). ``--hold`` leaves everything running until Ctrl-C for trying the vendor's
rostopic commands.
"""
from __future__ import annotations

import os
import subprocess
import sys
from typing import Any, List, Optional

from ..core import chassis
from ..core.settings import NODE_NAME
from ..sim import demo
from ..sim.roscore import RosCore


def command(pub: Any, left: int, right: int) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    pub.publish(DriverVelocity(driver=[DriverNode(add=chassis.ADDR_LEFT, VRPM=left),
                                       DriverNode(add=chassis.ADDR_RIGHT, VRPM=right)]))


PACKAGE = NODE_NAME


def config_path() -> str:
    """config/mctrl.yaml of the MCtrlNode package that ROS finds (an install space too),
    as ``$(find MCtrlNode)/config/mctrl.yaml`` in launch/mctrl.launch."""
    import rospkg
    try:
        return os.path.join(rospkg.RosPack().get_path(PACKAGE), "config", "mctrl.yaml")
    except rospkg.ResourceNotFound:
        return os.path.join(demo.SOURCE_TREE, "config", "mctrl.yaml")


def load_config(core: RosCore) -> None:
    """The node's parameters from config/mctrl.yaml, as launch/mctrl.launch loads them."""
    config = config_path()
    out = subprocess.run(["rosparam", "load", config, "/" + PACKAGE], env=core.env(),
                         capture_output=True, text=True, timeout=30)
    if out.returncode != 0:
        raise RuntimeError("rosparam load {} failed: {}".format(config, out.stderr.strip()))


def environment_hint() -> str:
    """How to get this ROS environment in another shell."""
    rosenv = os.path.join(demo.SOURCE_TREE, "dev", "rosenv")
    if os.path.exists(rosenv):
        return "source " + rosenv
    return "source the setup.bash of the workspace MCtrlNode is in"


class Ros1:
    """The demo's ROS 1 side: a private roscore, rosrun, a rospy client."""

    name = "demo"

    def __init__(self, workdir: str) -> None:
        self.core = RosCore(log_dir=workdir)
        self.pub = None

    def start(self) -> None:
        print("demo: starting roscore on {}".format(self.core.uri), flush=True)
        self.core.start()
        os.environ.update(self.core.env())
        load_config(self.core)

    def node_command(self, tty: str) -> List[str]:
        return ["rosrun", "MCtrlNode", "MCtrlNode", tty, "115200", "1", "1"]

    def env(self) -> dict:
        return self.core.env()

    def client(self) -> demo.Monitor:
        import rospy
        rospy.init_node("mctrl_demo", anonymous=True, disable_signals=True)
        from nav_msgs.msg import Odometry

        from dgvmsg.msg import DriverVelocity, EncounterV
        self.pub = rospy.Publisher("/CtrlCmd", DriverVelocity, queue_size=1, tcp_nodelay=True)
        mon = demo.Monitor()
        rospy.Subscriber("/DriverEncounterS", EncounterV, mon.on_encounters, queue_size=50)
        rospy.Subscriber("/odom", Odometry, mon.on_odom, queue_size=5)
        return mon

    def connected(self) -> bool:
        return self.pub is not None and self.pub.get_num_connections() > 0

    def send(self, left: int, right: int) -> None:
        command(self.pub, left, right)

    def hold_hint(self) -> str:
        return ("  export ROS_MASTER_URI={} ROS_IP=127.0.0.1\n"
                "  {}\n"
                "  rostopic echo /DriverEncounterS\n"
                "  rostopic pub -r 10 /CtrlCmd dgvmsg/DriverVelocity \"driver:\n"
                "  - add: 100\n    VRPM: 100\n  - add: 101\n    VRPM: 100\n  \"\n").format(
                    self.core.uri, environment_hint())

    def stop(self) -> None:
        self.core.stop()


def main(argv: Optional[List[str]] = None) -> int:
    return demo.main(argv, Ros1, __doc__, "sim")


if __name__ == "__main__":
    sys.exit(main())
