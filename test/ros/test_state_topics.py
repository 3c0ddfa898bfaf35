"""The state topics and diagnostics: levels, a subscriber that stops reading, a silent
controller, unknown parameters, two chassis in two namespaces, a late subscriber."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import time

import pytest

from helpers import holds_for, send_until, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator
from processes import up
from ros1_helpers import (
    Diag,
    Latest,
)
from ros_messages import StalledSubscriber, twist


def test_unknown_parameters_are_warned(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_wheel_seperation:=0.4", "_rate:=12")
    up(node, emu)
    assert wait_until(lambda: "unknown parameter ~wheel_seperation" in node.log(), 5.0)
    assert "~rate" not in node.log()


def test_state_topics_and_diagnostic_levels(roscore, emu, start_node, rosclient) -> None:
    from sensor_msgs.msg import BatteryState, RelativeHumidity, Temperature
    from std_msgs.msg import Bool
    subs = {name: Latest(rosclient, "/" + name, cls) for name, cls in (
        ("battery", BatteryState), ("temperature", Temperature), ("humidity", RelativeHumidity),
        ("bumper/front", Bool), ("bumper/rear", Bool), ("rc_override", Bool))}
    diag = Diag(rosclient)
    try:
        emu.firmware.set_reported(soc=55, voltage_raw=377, current_raw=-230, cycles=42,
                                  temperature=-3, humidity=64)
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: subs["battery"].last is not None and
                          diag.level("battery") is not None, 5.0)
        b = subs["battery"].last
        assert b.percentage == pytest.approx(0.55) and b.voltage == pytest.approx(37.7)
        assert b.current == pytest.approx(-2.3) and b.present and math.isnan(b.charge)
        assert b.power_supply_status == BatteryState.POWER_SUPPLY_STATUS_DISCHARGING
        assert b.power_supply_technology == BatteryState.POWER_SUPPLY_TECHNOLOGY_LION
        assert b.design_capacity == pytest.approx(20.0)
        flags = ("bumper/front", "bumper/rear", "rc_override")
        assert wait_until(lambda: all(subs[n].last is not None for n in
                                      ("temperature", "humidity") + flags), 3.0)
        assert subs["temperature"].last.temperature == -3.0
        assert subs["humidity"].last.relative_humidity == pytest.approx(0.64)
        assert [subs[n].last.data for n in flags] == [False, False, False]
        assert diag.level("battery") == 0 and diag.value("battery", "cycle count") == "42"

        emu.firmware.set_reported(soc=25, obstacle=p.OBST_FRONT, comm1=p.COMM1_RC | 0b0100,
                                  current_raw=120)
        assert wait_until(lambda: diag.level("battery") == 1, 4.0)
        assert wait_until(lambda: subs["bumper/front"].last.data, 2.0)
        assert wait_until(lambda: subs["rc_override"].last.data, 2.0)
        assert not subs["bumper/rear"].last.data
        assert wait_until(lambda: diag.level("motor drivers") == 2, 3.0)
        assert "LB" in diag.status("motor drivers").message
        assert diag.level("RC override") == 1 and diag.level("bumpers") == 1
        assert wait_until(lambda: subs["battery"].last.power_supply_status ==
                          BatteryState.POWER_SUPPLY_STATUS_CHARGING, 3.0)
        emu.firmware.set_reported(soc=10)
        assert wait_until(lambda: diag.level("battery") == 2, 4.0)
        # latched flags: a late subscriber gets the current state at once
        late = rosclient.wait_for_message("/bumper/front", Bool, 5.0)
        assert late.data

        emu.firmware.set_reported(comm2=p.COMM2_SENSOR1 | p.COMM2_BMS)
        assert wait_until(lambda: diag.level("BMS and sensors") == 1, 4.0)
        assert wait_until(lambda: not subs["battery"].last.present, 3.0)
        subs["temperature"].clear()
        assert holds_for(lambda: subs["temperature"].last is None, 1.5)   # sensor lost
        assert not subs["battery"].last.present and math.isnan(subs["battery"].last.voltage)
    finally:
        for s in subs.values():
            s.close()
        diag.sub.unregister()


def test_a_subscriber_that_stops_reading_stalls_nothing(roscore, emu, start_node,
                                                         rosclient) -> None:
    """A paused ``rostopic echo /odom | less``: its messages are missed (and counted),
    every other topic flows on from the same thread."""
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    diag = Diag(rosclient)
    enc = Latest(rosclient, "/DriverEncounterS", EncounterV)
    stalled = None
    missed = lambda: int(diag.value("serial link",  # noqa: E731
                                    "messages missed by subscribers not reading") or -1)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: enc.last is not None and missed() == 0, 10.0)
        stalled = StalledSubscriber(roscore.uri, "/odom", Odometry)
        # Its socket takes a few MB before it is full (~2 MB here; the kernel's buffer
        # tuning decides): frames at ~40x the line rate until the node counts a miss,
        # then the controller's own 50 Hz again.
        emu.faults.silent = True
        burst = p.encode_feedback(p.make_feedback((0, 0, 0, 0))) * 80

        def fed_until_missed() -> bool:
            emu.inject(burst)
            return missed() > 0
        assert wait_until(fed_until_missed, 60.0), node.log()    # it did fill
        emu.faults.silent = False
        seq = enc.last.cnt[0].header.seq
        assert wait_until(lambda: enc.last.cnt[0].header.seq >= seq + 25, 5.0)
        assert diag.level("serial link") == 0
    finally:
        if stalled is not None:
            stalled.close()
        enc.close()
        diag.sub.unregister()


def test_silent_controller_turns_the_link_error_within_1_s(roscore, emu, start_node,
                                                            rosclient) -> None:
    diag = Diag(rosclient)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: diag.level("serial link") == 0, 5.0)
        emu.faults.silent = True
        t0 = time.monotonic()
        assert wait_until(lambda: diag.level("serial link") == 2, 3.0)
        assert time.monotonic() - t0 < 1.0
        assert "silent" in diag.status("serial link").message
        n = len(emu.received)
        assert emu.wait_for(lambda: len(emu.received) > n + 3, 2.0)   # commands still sent
        emu.faults.silent = False
        assert wait_until(lambda: diag.level("serial link") == 0, 3.0)
        emu.faults.corrupt_next(3, "length")
        assert wait_until(lambda: diag.value("serial link", "rejected length values")
                          == "0x30 x3", 4.0)
        emu.unplug()                                 # the port goes, then comes back
        assert wait_until(lambda: diag.level("serial link") == 2 and
                          "not open" in diag.status("serial link").message, 3.0)
        emu.replug()                # connected again (WARN: the rejected frames still count)
        assert wait_until(lambda: diag.level("serial link") == 1 and
                          diag.status("serial link").message.startswith("connected"), 5.0)
    finally:
        diag.sub.unregister()


# --- several chassis on one master ------------------------------------------------------------
def test_two_chassis_in_two_namespaces(roscore, tmp_path, rosclient) -> None:
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    emus = [emulator.Emulator(link_path=str(tmp_path / "tty{}".format(i))).start()
            for i in (1, 2)]
    procs = []
    try:
        for i, e in enumerate(emus, 1):
            log = open(str(tmp_path / "launch{}.log".format(i)), "wb")
            procs.append(subprocess.Popen(
                ["roslaunch", "MCtrlNode", "mctrl.launch", "port:=" + e.path,
                 "ns:=robot{}".format(i), "frame_prefix:=robot{}/".format(i)],
                env=roscore.env(), stdout=log, stderr=subprocess.STDOUT,
                start_new_session=True))
            log.close()
        for e in emus:
            assert e.wait_for(lambda: len(e.received) > 0, 30.0)
        pub = rosclient.Publisher("/robot1/cmd_vel", Twist, queue_size=1)
        assert wait_until(lambda: pub.get_num_connections() > 0, 15.0)
        t0 = time.monotonic()
        assert send_until(lambda: pub.publish(twist(0.3, 0.0)),
                          lambda: any(c.left_rpm > 0 for c in emus[0].commands_since(t0)))
        assert all(c.left_rpm == 0 for c in emus[1].commands_since(t0))
        o2 = rosclient.wait_for_message("/robot2/odom", Odometry, 10.0)
        assert o2.header.frame_id == "robot2/odom" and o2.child_frame_id == "robot2/base_link"
        pub.unregister()
    finally:
        for pr in procs:
            os.killpg(pr.pid, signal.SIGINT)
        for pr in procs:
            pr.wait(30)
        for e in emus:
            assert e.last_command().is_stop
            e.stop()


def test_a_subscriber_that_comes_later_gets_the_next_frame(roscore, emu, start_node,
                                                           rosclient) -> None:
    """Nothing is published while nobody subscribes; one who comes gets data at once."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from tf2_msgs.msg import TFMessage

    from dgvmsg.msg import EncounterV
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    for topic, cls in (("/tf", TFMessage), ("/odom", Odometry), ("/joint_states", JointState),
                       ("/DriverEncounterS", EncounterV)):
        assert rosclient.wait_for_message(topic, cls, 10.0) is not None, topic
