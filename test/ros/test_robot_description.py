"""The model as a ROS integrator meets it: check_urdf, the launch files, robot_state_
publisher's TF following the wheels, and RViz drawing the robot (headless, Xvfb)."""
from __future__ import annotations

import contextlib
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET
from typing import Any, Dict, List, Tuple

import pytest

from helpers import ROOT, wait_until
from mctrl_node.core import description
from mctrl_node.core.settings import Settings
from mctrl_node.sim import harness, tour
from ros_messages import twist

MODEL = os.path.join(ROOT, "urdf", "fourdriver.urdf")


def launch(roscore, tmp_path, name: str, *args: str, env=None) -> "subprocess.Popen[bytes]":
    return harness.spawn(["roslaunch", "MCtrlNode", name] + list(args),
                         env or roscore.env(), str(tmp_path / (name + ".log")))


def stop(proc, roscore) -> None:
    assert harness.stop_process(proc, signal.SIGINT, timeout=30.0) is not None
    import xmlrpc.client
    master = xmlrpc.client.ServerProxy(roscore.uri)
    for name in ("/robot_description", "/MCtrlNode"):       # the next test starts clean
        master.deleteParam("/mctrl_test", name)


@pytest.mark.parametrize("prefix,control", [("", False), ("robot1/", False), ("", True)])
def test_check_urdf_accepts_the_model(tmp_path, prefix: str, control: bool) -> None:
    """The model, and the model with its <ros2_control> block (urdfdom reads past it)."""
    path = MODEL
    if prefix or control:
        path = str(tmp_path / "made.urdf")
        s = Settings(base_frame=prefix + "base_link")
        with open(path, "w") as f:
            f.write(description.urdf(s, prefix, "/robot1" if control else None))
    out = subprocess.run(["check_urdf", path], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "root Link: {}base_link has 5 child(ren)".format(prefix) in out.stdout


def test_the_launch_files_start_robot_state_publisher_unless_told_not_to(roscore) -> None:
    def nodes(name: str, *args: str) -> List[str]:
        out = subprocess.run(["roslaunch", "--nodes", "MCtrlNode", name] + list(args),
                             env=roscore.env(), capture_output=True, text=True, timeout=60)
        assert out.returncode == 0, out.stderr
        return out.stdout.split()
    assert "/robot_state_publisher" in nodes("mctrl.launch")
    assert "/robot1/robot_state_publisher" in nodes("mctrl.launch", "ns:=robot1")
    assert "/robot_state_publisher" in nodes("sim.launch")
    assert not [n for n in nodes("mctrl.launch", "robot_state_publisher:=false")
                + nodes("sim.launch", "robot_state_publisher:=false")
                if "robot_state_publisher" in n]
    assert {"/rviz", "/mctrl_tour", "/robot_state_publisher"} <= set(nodes("view.launch"))


def test_a_prefixed_chassis_gets_a_model_whose_root_is_the_nodes_base_frame(roscore) -> None:
    import yaml
    out = subprocess.run(["roslaunch", "--dump-params", "MCtrlNode", "mctrl.launch",
                          "ns:=robot1", "frame_prefix:=robot1/"], env=roscore.env(),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    params = yaml.safe_load(out.stdout)
    robot = ET.fromstring(params["/robot1/robot_description"])
    base = params["/robot1/MCtrlNode/base_frame"]
    assert base == "robot1/base_link"
    assert [k.get("name") for k in robot.iter("link")][:2] == [base, "robot1/base_footprint"]
    assert {j.get("name") for j in robot.iter("joint")} >= set(
        params["/robot1/MCtrlNode/joint_names"])


class Collect:
    """/tf wheel transforms and /joint_states positions, by stamp."""

    def __init__(self, rospy) -> None:
        from sensor_msgs.msg import JointState
        from tf2_msgs.msg import TFMessage
        self.tf: Dict[int, Dict[str, Any]] = {}
        self.joints: Dict[int, Dict[str, float]] = {}
        self._lock = threading.Lock()
        self.subs = [rospy.Subscriber("/tf", TFMessage, self._on_tf, queue_size=200),
                     rospy.Subscriber("/joint_states", JointState, self._on_joints,
                                      queue_size=200)]

    def _on_tf(self, msg) -> None:
        with self._lock:
            for t in msg.transforms:
                if t.header.frame_id == "base_link":
                    self.tf.setdefault(t.header.stamp.to_nsec(), {})[t.child_frame_id] = t

    def _on_joints(self, msg) -> None:
        with self._lock:
            self.joints[msg.header.stamp.to_nsec()] = dict(zip(msg.name, msg.position))

    def matched(self) -> List[Tuple[Dict[str, float], Dict[str, Any]]]:
        with self._lock:
            return [(self.joints[k], self.tf[k]) for k in sorted(self.tf)
                    if k in self.joints and len(self.tf[k]) == 4]

    def standing(self) -> bool:
        """The last two matched joint states are the same: the wheels stopped."""
        pairs = self.matched()
        return len(pairs) > 2 and pairs[-1][0] == pairs[-2][0]

    def close(self) -> None:
        for s in self.subs:
            s.unregister()


def pitch(q) -> float:
    """The angle of a rotation about y."""
    assert abs(q.x) < 1e-9 and abs(q.z) < 1e-9
    return 2.0 * math.atan2(q.y, q.w)


def test_tf_has_the_wheels_at_the_models_offsets_turning_as_the_encoders_count(
        roscore, rosclient, cmd_vel, tmp_path) -> None:
    proc = launch(roscore, tmp_path, "sim.launch", "link:={}".format(tmp_path / "tty"))
    seen = Collect(rosclient)
    try:
        assert wait_until(lambda: cmd_vel.get_num_connections() > 0 and seen.matched(), 60.0), \
            open(str(tmp_path / "sim.launch.log")).read()[-3000:]
        end = time.monotonic() + 2.5
        while time.monotonic() < end:                       # forward, then a left turn
            cmd_vel.publish(twist(0.4, 0.0 if time.monotonic() < end - 1.0 else 1.0))
            time.sleep(0.05)   # pacing: a commander at 20 Hz
        cmd_vel.publish(twist(0.0, 0.0))
        assert wait_until(seen.standing, 5.0), "the wheels did not stop"   # all of it is in
    finally:
        seen.close()
        stop(proc, roscore)
    pairs = seen.matched()
    model = {w.link: w for w in description.wheels(Settings())}
    assert len(pairs) > 20
    for positions, transforms in pairs:
        for link, t in transforms.items():
            w = model[link]
            tr = t.transform.translation
            assert (tr.x, tr.y, tr.z) == pytest.approx(w.xyz, abs=1e-9)
            turned = pitch(t.transform.rotation) - positions[w.joint]
            assert abs(math.atan2(math.sin(turned), math.cos(turned))) < 1e-6
    first, last = pairs[0][0], pairs[-1][0]
    travel = {j: last[j] - first[j] for j in first}
    assert all(v > 2.0 for v in travel.values()), travel      # > 2 rad: 0.26 m forward
    assert travel["front_right_wheel_joint"] > travel["front_left_wheel_joint"] + 0.5  # left turn


# --- RViz, headless ------------------------------------------------------------------
BODY_PIXELS = 1500       # the body is ~150 x 100 px in the shipped view at 1024 x 720


def is_body(p: Tuple[int, int, int]) -> bool:
    """The model's orange (lit or shaded); nothing else RViz draws here is orange."""
    r, g, b = p
    return r > 110 and r - g > 45 and g - b > 30


def body(image) -> Tuple[int, float, float]:
    """How many body pixels, and their centre (x, y)."""
    n = sx = sy = 0
    for y, row in enumerate(image.rows):
        for x, p in enumerate(row):
            if is_body(p):
                n += 1
                sx += x
                sy += y
    return n, (sx / n if n else 0.0), (sy / n if n else 0.0)


def test_make_view_shows_the_chassis_driving_in_rviz_until_ctrl_c(tmp_path) -> None:
    """What `make view` runs, on a headless display: the picture shows the model, it
    moves, and Ctrl-C ends everything it started."""
    from screen import Display
    if shutil.which("rviz") is None or shutil.which("Xvfb") is None:
        pytest.skip("RViz or Xvfb is not installed here (apt-get install rviz xvfb)")
    with Display(str(tmp_path / "x")) as display:
        env = dict(os.environ, DISPLAY=display.name, LIBGL_ALWAYS_SOFTWARE="1")
        env.pop("ROS_MASTER_URI", None)                   # make view brings its own
        for attempt in range(2):
            log = str(tmp_path / "view{}.log".format(attempt))
            proc = harness.spawn([sys.executable, "-m", "mctrl_node.sim.view"], env, log)
            try:
                shots = [body(display.pixels())]

                def drawn_or_crashed() -> bool:
                    shots.append(body(display.pixels()))
                    return shots[-1][0] > BODY_PIXELS or bool(RVIZ_DIED.search(open(log).read()))
                assert wait_until(drawn_or_crashed, 90.0, step=1.0), "no robot in RViz ({}):\n{}" \
                    .format(shots[-1:], open(log).read()[-3000:])
                again = shots[-1][0] <= BODY_PIXELS and attempt == 0   # it crashed
                if not again:
                    assert shots[-1][0] > BODY_PIXELS, open(log).read()[-3000:]
                    assert wait_until(lambda: moved(shots[-1], body(display.pixels())), 30.0,
                                      step=1.0), "the robot did not move in RViz"
                    if os.environ.get("MCTRL_VIEW_SHOT"):  # the docs' picture: most of a lap
                        time.sleep(tour.LAP_SECONDS * 0.8)   # pacing: most of a lap on
                    image = display.pixels()
            finally:
                with contextlib.suppress(ProcessLookupError):  # gone, if RViz died
                    os.killpg(proc.pid, signal.SIGINT)            # Ctrl-C in its terminal
                status = proc.wait(60)
            if not again:
                break
            # software GL's RViz died of a signal before it drew: roslaunch ended it all
            print("rviz died of a signal as it started: once more")
    text = open(log).read()
    assert status == 0, text[-3000:]
    # Ctrl-C stops the emulator with the node, so the stop frame may find no controller;
    # what must hold is a clean exit of everything (the stop frame: test_node, safety.md)
    assert "Traceback" not in text, text[-3000:]
    with pytest.raises(ProcessLookupError):
        os.killpg(proc.pid, 0)                                # nothing of it is left
    image.png(str(tmp_path / "view.png"))
    if os.environ.get("MCTRL_VIEW_SHOT"):        # refreshes docs/images/view.png
        image.png(os.environ["MCTRL_VIEW_SHOT"])
    print("rviz: body {} px at ({:.0f}, {:.0f}); {}".format(*body(image), tmp_path / "view.png"))


# roslaunch's line when RViz (a required node) dies of a signal, as software GL's
# sometimes does when it starts on a loaded machine
RVIZ_DIED = re.compile(r"REQUIRED process \[rviz-\d+\] has died!.*?exit code -\d+", re.S)


def moved(a: Tuple[int, float, float], b: Tuple[int, float, float]) -> bool:
    return b[0] > BODY_PIXELS and math.hypot(b[1] - a[1], b[2] - a[2]) > 20.0


# --- a model the node is given ----------------------------------------------------------
@pytest.mark.parametrize("separation, warned", [(0.5, False), (0.62, True)])
def test_the_node_says_when_robot_description_disagrees_with_its_odometry(
        roscore, emu, start_node, separation: float, warned: bool) -> None:
    import xmlrpc.client

    from processes import up
    master = xmlrpc.client.ServerProxy(roscore.uri)
    model = description.urdf(Settings(wheel_separation=separation))
    master.setParam("/mctrl_test", "/robot_description", model)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
    finally:
        master.deleteParam("/mctrl_test", "/robot_description")
    line = [ln for ln in node.log().splitlines() if "robot_description" in ln]
    if warned:
        assert len(line) == 1, node.log()
        assert "0.620 m from the other side, ~wheel_separation is 0.500 m" in line[0]
        assert "mctrl-tool urdf" in line[0]
    else:
        assert line == [], line


def test_make_view_without_a_display_says_so_in_one_line() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    out = subprocess.run([sys.executable, "-m", "mctrl_node.sim.view"], env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.count("\n") == 1 and "no display (DISPLAY is not set)" in out.stderr
