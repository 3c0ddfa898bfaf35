"""The managed node (``-p managed:=true``) through the standard lifecycle services, as
``ros2 lifecycle set``, nav2's lifecycle_manager and launch_ros drive it: every row of
docs/ros2.md's state table, clean failures, a signal in every state."""
from __future__ import annotations

import itertools
import signal
import time

import pytest

from helpers import holds_for, wait_until
from mctrl_node.common import startup
from processes import subscribers
from ros2_helpers import Lifecycle, Recorder, command_publisher, drive_until
from ros_messages import cmd
from wire import frames_in_window, sides_since

MANAGED = ("--ros-args", "-p", "managed:=true")
#: Each test's node in a namespace of its own: a service of the previous test's node,
#: gone but still in the graph for a moment, would take (and lose) the first request.
NAMESPACES = ("/lc{}".format(i) for i in itertools.count())


def managed_node(rcl, start_node2, port: str, *ros: str):
    """A managed node on ``port`` in a fresh namespace, with the ROS arguments ``ros``;
    its process, lifecycle client and namespace."""
    ns = next(NAMESPACES)
    node = start_node2(port, "115200", "1", "1", *MANAGED, "-r", "__ns:=" + ns, *ros)
    assert wait_until(lambda: "managed node: unconfigured" in node.log(), 20.0), node.log()
    return node, Lifecycle(rcl, ns + "/MCtrlNode"), ns


def port_is_free(path: str) -> bool:
    """Another program can open the port exclusively (and closes it again)."""
    try:
        opened = startup.claim_or_refuse(path, 115200)
    except startup.Refused:
        return False
    assert opened is not None
    opened.close()
    return True


@pytest.fixture
def managed(rcl, emu, start_node2):
    """A managed node on the emulator, its lifecycle client, a CtrlCmd publisher, its
    namespace."""
    node, life, ns = managed_node(rcl, start_node2, emu.path, "-p", "cmd_timeout:=0.0")
    yield node, life, command_publisher(rcl, ns + "/CtrlCmd"), ns
    life.close()


def test_unconfigured_the_port_is_closed_and_nothing_is_written(managed, emu) -> None:
    node, life, _, ns = managed
    assert life.state() == "unconfigured"
    assert holds_for(lambda: not emu.received, 0.5) and port_is_free(emu.path)
    assert "ros2 lifecycle set {}/MCtrlNode configure".format(ns) in node.log()


def test_inactive_brakes_ignores_commands_and_still_publishes_feedback(rcl, managed,
                                                                       emu) -> None:
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    node, life, pub, ns = managed
    odom = Recorder(rcl, Odometry, ns + "/odom")
    enc = Recorder(rcl, EncounterV, ns + "/DriverEncounterS")
    assert life.set("configure") and life.state() == "inactive"
    assert not port_is_free(emu.path)                        # claimed exclusively
    t0 = time.monotonic()
    heard = frames_in_window(emu, t0 + 0.5, 2.0)              # past what configure wrote
    assert all(c.is_stop for c in emu.commands_since(t0))     # braked stop frames...
    assert 10 <= len(heard) <= 30, len(heard)                 # ...at the keepalive's 10 Hz
    assert wait_until(lambda: subscribers(pub) > 0, 10.0)
    t1 = time.monotonic()
    for _ in range(10):
        cmd(pub, (100, 300), (101, 300))
        time.sleep(0.05)   # pacing: a commander at 20 Hz
    assert all(s == (0, 0) for s in sides_since(emu, t1))     # ...and commands not obeyed
    assert node.log().count("CtrlCmd not obeyed: the node is inactive") == 1   # throttled
    assert "ros2 lifecycle set {}/MCtrlNode activate".format(ns) in node.log()
    enc.wait(3)
    odom.wait(3)                                              # a technician sees the encoders


def test_active_obeys_and_deactivating_stops_within_a_keepalive_period(managed,
                                                                       emu) -> None:
    node, life, pub, ns = managed
    assert life.set("configure") and life.set("activate") and life.state() == "active"
    assert wait_until(lambda: subscribers(pub) > 0, 10.0)
    drive_until(emu, pub, 400)                                # cmd_timeout 0: it would go on
    asked = time.monotonic()
    assert life.set("deactivate")
    answered = time.monotonic()
    assert emu.wait_for(lambda: any(c.is_stop for c in emu.commands_since(asked)), 2.0)
    first_stop = next(r.time for r in emu.received_since(asked) if r.command.is_stop)
    assert first_stop <= answered + 0.1, (first_stop - asked, answered - asked)

    def stopped() -> bool:
        """Every frame from the first stop frame on (in wire order) is a stop."""
        return all(c.is_stop for c in emu.commands_from(asked, lambda c: c.is_stop))
    assert holds_for(stopped, 0.5)
    assert life.set("activate")
    assert holds_for(stopped, 0.3), "a command from before the deactivation drives again"
    drive_until(emu, pub, 250)                                # a new one does


def test_cleanup_stops_releases_the_port_and_configure_makes_it_again(rcl, managed,
                                                                      emu) -> None:
    node, life, pub, ns = managed
    assert life.set("configure") and life.set("activate")
    assert wait_until(lambda: subscribers(pub) > 0, 10.0)
    drive_until(emu, pub, 300)
    assert life.set("deactivate") and life.set("cleanup") and life.state() == "unconfigured"
    assert emu.last_command().is_stop and port_is_free(emu.path)
    n = len(emu.received)
    assert holds_for(lambda: len(emu.received) == n, 0.3)     # nothing after the stop
    assert life.set("configure") and life.set("activate")
    publishers = rcl.node.get_publishers_info_by_topic(ns + "/odom")
    assert len(publishers) == 1, publishers                   # made again, not twice
    assert wait_until(lambda: subscribers(pub) > 0, 10.0)
    drive_until(emu, pub, 350)


def test_shutdown_from_active_ends_with_the_stop_frame(managed, emu) -> None:
    node, life, pub, ns = managed
    assert life.set("configure") and life.set("activate")
    assert wait_until(lambda: subscribers(pub) > 0, 10.0)
    drive_until(emu, pub, 300)
    assert life.set("shutdown") and life.state() == "finalized"
    assert emu.last_command().is_stop and port_is_free(emu.path)
    assert not life.set("configure")                          # finalized stays so
    assert node.stop() == 0


def test_configure_fails_with_the_reason_on_a_bad_parameter(rcl, emu, start_node2) -> None:
    for bad in ("rate:=-1.0", "idle_mode:=float", "rate:=fast"):
        node, life, _ = managed_node(rcl, start_node2, emu.path, "-p", bad)
        assert not life.set("configure") and life.state() == "unconfigured"
        assert wait_until(lambda: "configure failed" in node.log(), 5.0), node.log()
        name = bad.split(":=")[0]
        assert name in node.log().split("configure failed", 1)[1], node.log()
        assert not emu.received and port_is_free(emu.path)
        assert node.stop() == 0 and "Traceback" not in node.log()
        life.close()


def test_configure_fails_on_a_busy_port_with_todays_sentence(rcl, emu, start_node2) -> None:
    held = startup.claim(emu.path, 115200)
    node, life, _ = managed_node(rcl, start_node2, emu.path)
    try:
        assert not life.set("configure") and life.state() == "unconfigured"
        assert "in use by another program" in node.log()
        assert startup.BUSY.format("").strip() in node.log()
    finally:
        held.close()
    assert life.set("configure") and life.state() == "inactive"   # free now: it configures
    life.close()


@pytest.mark.parametrize("reach", [(), ("configure",), ("configure", "activate"),
                                   ("configure", "activate", "shutdown")])
def test_a_signal_in_every_state_ends_with_the_stop_frame_last(rcl, emu, start_node2,
                                                               reach) -> None:
    for sig in (signal.SIGINT, signal.SIGTERM):
        node, life, ns = managed_node(rcl, start_node2, emu.path, "-p", "cmd_timeout:=0.0")
        pub = command_publisher(rcl, ns + "/CtrlCmd")
        for label in reach:
            assert life.set(label), label
            if label == "activate":
                assert wait_until(lambda: subscribers(pub) > 0, 10.0)
                drive_until(emu, pub, 100 + sig)
        n = len(emu.received)
        assert node.stop(sig) == 0, node.log()
        if reach:
            assert emu.last_command().is_stop
        else:
            assert len(emu.received) == n == 0                # never opened, never written
        assert port_is_free(emu.path)
        life.close()


def test_an_error_in_a_transition_leaves_the_port_closed_and_the_motors_stopped(
        emu, monkeypatch) -> None:
    """Fault injection: the port fails while configuring, after the core opened it."""
    import rclpy
    from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

    from mctrl_node.core.settings import make_settings
    from mctrl_node.ros2 import lifecycle, params
    from mctrl_node.ros2 import node as ros2_node

    def failing_start(driver) -> None:
        driver.link.start()
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(ros2_node.Driver, "start", failing_start)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = LifecycleNode("mctrl_fault", context=ctx)
    try:
        params.declare(node)

        def make():
            s = make_settings(params.values(node), {"port": emu.path})
            return ros2_node.Driver(node, s, startup.claim(s.port, s.baud), None)
        node.add_managed_entity(lifecycle.ManagedDriver(node, make))
        assert node.trigger_configure() == TransitionCallbackReturn.ERROR
        # rclpy has no public getter of its own state: on_error took it back here
        assert node._state_machine.current_state[1] == "unconfigured"
        assert emu.wait_for(lambda: bool(emu.received), 2.0)
        assert emu.last_command().is_stop and port_is_free(emu.path)
        assert [p.topic_name for p in node.publishers] == ["/parameter_events"]  # rclpy's
    finally:
        node.destroy_node()
        ctx.shutdown()
