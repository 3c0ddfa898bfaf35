"""The ROS 1 node's start-up: ``main`` (``rosrun MCtrlNode MCtrlNode``) and what it does
before and while it registers: wait for the master, claim the port, read the parameters.

The vendor's command line run twice must not let the second node make the master shut
the first one down, so the port is opened (exclusively) before ``rospy.init_node``. The
order is ``common.startup``'s.
"""
from __future__ import annotations

import signal
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import rosgraph
import rospy
import serial

from ..common import startup
from ..common.parameters import private_words
from ..core import settings
from ..core.link import LinkError
from ..core.settings import NODE_NAME, USAGE, UsageError, make_settings, unknown
from .node import Driver


def read_private_params() -> Dict[str, Any]:
    """Every private parameter of this node, by its name below ``~``."""
    ns = rospy.get_name() + "/"
    out: Dict[str, Any] = {}
    for full in rospy.get_param_names():
        if full.startswith(ns):
            out[full[len(ns):]] = rospy.get_param(full)
    return out


def wait_for_master(poll: float = 1.0) -> None:
    """Block until the ROS master answers, saying once what we wait for (as roscpp does)."""
    uri = rosgraph.get_master_uri()
    if rosgraph.is_master_online(uri):
        return
    print("MCtrlNode: waiting for the ROS master at {} (is roscore running? is "
          "ROS_MASTER_URI right?)".format(uri), file=sys.stderr, flush=True)
    while not rosgraph.is_master_online(uri):
        time.sleep(poll)


def early_port(full_argv: Sequence[str], args: Dict[str, Any]) -> Tuple[str, int]:
    """The port and baud this node will use, found before it registers with the master:
    positional argument, then ``_port:=`` on the command line, then ~port on the
    parameter server, then the default (the same order init_node and make_settings use)."""
    private = private_words(full_argv[1:])
    name = rosgraph.names.load_mappings(full_argv).get("__name", NODE_NAME)
    full = rosgraph.names.ns_join(rosgraph.names.get_ros_namespace(argv=full_argv), name)
    master = rosgraph.Master(full)
    defaults = settings.defaults()

    def get(key: str) -> Any:
        if key in args:
            return args[key]
        if key in private:
            return private[key]
        try:
            if master.hasParam(full + "/" + key):
                return master.getParam(full + "/" + key)
        except (rosgraph.MasterError, OSError):
            pass
        return defaults[key]

    return settings.early_port(get)


def claim_port(full_argv: Sequence[str], args: Dict[str, Any]) -> Optional[serial.Serial]:
    """Open the port before registering: when another driver holds it, fail now, so a
    second node with the same name does not make the master shut the first one down."""
    try:
        port, baud = early_port(full_argv, args)
    except UsageError:
        return None   # reported with the other parameters after init_node
    return startup.claim(port, baud)


def defer_signals() -> None:
    """SIGINT and SIGTERM shut rospy down on a thread of their own, not in the handler.

    rospy's handler runs the shutdown hooks wherever the signal found the main thread;
    found in a call to the master (start-up's registrations, a log line's first
    parameter lookup), that thread holds the lock every call to the master takes, and
    the hooks' unregistering waited for it forever: the stop frame sent, the node never
    gone. The thread is not a daemon: the process ends after the hooks have run."""
    def shut_down(sig: int, _frame: Any) -> None:
        threading.Thread(target=rospy.signal_shutdown, args=("signal-{}".format(sig),),
                         name="signal-shutdown").start()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, shut_down)


def main(argv: Optional[List[str]] = None) -> int:
    startup.line_buffered()
    full_argv = list(sys.argv if argv is None else argv)
    argv = rospy.myargv(full_argv)
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(USAGE)
        return 0
    try:
        args, _ = startup.command_line(argv)
    except UsageError as err:
        return startup.fail("{}. {}".format(err, USAGE), 2)
    try:
        wait_for_master()
        opened = claim_port(full_argv, args)
        rospy.init_node(NODE_NAME)
        defer_signals()
    except KeyboardInterrupt:
        return 130
    except LinkError as err:
        return startup.fail(startup.BUSY.format(err), 1)
    except rospy.ROSInitException as err:
        return startup.fail("cannot start the ROS node: {}".format(err), 1)
    return run(args, opened)


def run(args: dict, opened: Optional[serial.Serial]) -> int:
    """The registered node: check the parameters, then spin until shutdown."""
    params = read_private_params()
    try:
        settings = make_settings(params, args)
    except UsageError as err:
        return startup.bad_settings(err, USAGE, opened, rospy.logfatal)
    for name in unknown(params):
        rospy.logwarn("unknown parameter ~%s is ignored (a typo? see config/mctrl.yaml)", name)
    return startup.serve(settings, opened, Driver, wait, rospy.loginfo, rospy.logfatal)


def wait(_node: startup.Node) -> None:
    """Until rospy shuts down, the objects of start-up frozen out of collections."""
    startup.freeze()
    rospy.spin()
