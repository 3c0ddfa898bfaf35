"""A ROS 2 workspace that clones this repository into src/ builds with colcon, as
docs/ros2.md tells a user; without the dgvmsg link, CMake says which link to make."""
from __future__ import annotations

import os
import subprocess

from helpers import ROOT


def clean_env() -> dict:
    """This shell's ROS 2 environment without the project's own workspace."""
    env = dict(os.environ)
    venv = env["VIRTUAL_ENV"]
    env.update(AMENT_PREFIX_PATH=venv, CMAKE_PREFIX_PATH=venv)
    # the wheels re-exec python once with their LD_LIBRARY_PATH, unless this says done
    for var in ("PYTHONPATH", "COLCON_PREFIX_PATH", "LD_LIBRARY_PATH",
                "_ROS_WHEELS_BOOTSTRAP_COMPLETE"):
        env.pop(var, None)
    env["PATH"] = ":".join(p for p in env["PATH"].split(":") if "/ws/install/" not in p)
    return env


def colcon(ws, env) -> subprocess.CompletedProcess:
    return subprocess.run(["colcon", "build", "--event-handlers", "console_direct-"],
                          cwd=str(ws), env=env, capture_output=True, text=True, timeout=600)


def test_a_clone_in_src_builds_and_runs(tmp_path) -> None:
    src = tmp_path / "ws" / "src"
    src.mkdir(parents=True)
    subprocess.run(["git", "clone", "-q", ROOT, str(src / "MCtrlNode")], check=True,
                   timeout=120)
    os.symlink(str(src / "MCtrlNode" / "dgvmsg"), str(src / "dgvmsg"))
    env = clean_env()
    out = colcon(tmp_path / "ws", env)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    install = tmp_path / "ws" / "install"
    for name in ("MCtrlNode", "mctrl-sim", "mctrl-tool", "mctrl-tour"):
        assert os.access(str(install / "MCtrlNode" / "lib" / "MCtrlNode" / name), os.X_OK)
    share = install / "MCtrlNode" / "share" / "MCtrlNode"
    for rel in ("config/mctrl.ros2.yaml", "launch/mctrl.launch.xml", "launch/sim.launch.xml",
                "launch/view.launch.xml", "urdf/fourdriver.urdf", "rviz/mctrl.ros2.rviz",
                "package.xml"):
        assert (share / rel).is_file(), rel
    assert (install / "dgvmsg" / "share" / "dgvmsg" / "mapping_rules.yaml").is_file()
    standin = os.path.join(os.environ["VIRTUAL_ENV"], "..", "ws", "install", "tf2_msgs",
                           "share", "tf2_msgs", "package.bash")   # as a system's tf2_msgs
    script = ("source {0} && source install/setup.bash && cd / && python3 -c "
              "'import mctrl_node, dgvmsg.msg; print(mctrl_node.__file__)' && "
              "{lib}/MCtrlNode --help && "
              # what the launch files' $(command ...) runs for robot_state_publisher
              "{lib}/mctrl-tool urdf --config {share}/config/mctrl.ros2.yaml".format(
                  standin, lib=install / "MCtrlNode" / "lib" / "MCtrlNode", share=share))
    run = subprocess.run(["bash", "-c", script], cwd=str(tmp_path / "ws"), env=env,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert str(install) in run.stdout            # the install space's copy, not the clone's
    assert "usage: ros2 run MCtrlNode MCtrlNode" in run.stdout
    with open(str(share / "urdf" / "fourdriver.urdf"), encoding="utf-8") as f:
        assert run.stdout.endswith(f.read())      # the installed model, made again


def test_without_the_dgvmsg_link_cmake_names_it(tmp_path) -> None:
    src = tmp_path / "ws" / "src"
    src.mkdir(parents=True)
    subprocess.run(["git", "clone", "-q", ROOT, str(src / "MCtrlNode")], check=True,
                   timeout=120)
    out = colcon(tmp_path / "ws", clean_env())
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "the message package 'dgvmsg' was not found" in text, text[-3000:]
    assert "ln -s {}/dgvmsg".format(src / "MCtrlNode") in text


#: System keys of rosdep's base rules (python.yaml) the package uses; the rest must be
#: ROS 2 packages.
SYSTEM_KEYS = {"python3-serial", "python3-yaml", "python3-ruamel.yaml", "python3-numpy",
               "python3-scipy", "python3-matplotlib", "python3-pytest", "python3-hypothesis",
               "liburdfdom-tools", "xvfb"}
#: ROS 2 packages of Jazzy and Kilted that PyPI has no wheel of, so no index here.
NO_WHEEL = {"robot_state_publisher"}


def test_every_ros2_dependency_key_is_a_ros2_package_or_a_system_key() -> None:
    """What `rosdep install` needs here: each key of the ROS 2 conditions names a package
    in this distribution's index (the wheels', or the workspace's) or a system key."""
    from ament_index_python.packages import get_packages_with_prefixes
    from catkin_pkg.package import parse_package
    known = set(get_packages_with_prefixes())
    for where in ("package.xml", "dgvmsg/package.xml"):
        pkg = parse_package(os.path.join(ROOT, where))
        pkg.evaluate_conditions({"ROS_VERSION": "2"})
        keys = {d.name for tag in ("buildtool_depends", "build_depends", "exec_depends",
                                   "test_depends") for d in getattr(pkg, tag)
                if d.evaluated_condition}
        missing = sorted(k for k in keys if k not in known | SYSTEM_KEYS | NO_WHEEL)
        assert not missing, (where, missing)
        assert "rospy" not in keys and "catkin" not in keys
