"""The package itself: message compatibility, Python 3.8 syntax, layout, build errors."""
from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from typing import Dict, List, Optional, Set

import pytest

from helpers import ROOT

VENDOR_MD5 = {
    "dgvmsg/DriverVelocity": "97330beae4312907dc78de56d0603bd5",
    "dgvmsg/EncounterV": "2da812357f3c8c503991e46840b0a125",
}
VENDOR_FIELDS = {
    "DriverNode": [("string", "name"), ("int32", "add"), ("int32", "VRPM"), ("float64", "Vspeed")],
    "DriverVelocity": [("dgvmsg/DriverNode[]", "driver")],
    "Encounter": [("std_msgs/Header", "header"), ("int32", "devadd"), ("time", "now"),
                  ("uint32", "encounter"), ("uint16", "DrivStatus")],
    "EncounterV": [("dgvmsg/Encounter[]", "cnt")],
}
#: Ours, beside the vendor's (their MD5 sums stay the vendor's).
OWN_FIELDS = {
    "MotionState": [("std_msgs/Header", "header"), ("bool", "can_move"),
                    ("string[]", "reasons"), ("string", "detail")],
}


@pytest.mark.parametrize("msg_type,md5", sorted(VENDOR_MD5.items()))
def test_message_md5_sums_equal_the_vendors(msg_type: str, md5: str) -> None:
    import dgvmsg.msg
    cls = getattr(dgvmsg.msg, msg_type.split("/")[1])
    assert cls._md5sum == md5
    out = subprocess.run(["rosmsg", "md5", msg_type], capture_output=True, text=True, timeout=30)
    assert out.stdout.strip() == md5


@pytest.mark.parametrize("name", sorted(dict(VENDOR_FIELDS, **OWN_FIELDS)))
def test_message_fields_are_the_vendors_and_ours(name: str) -> None:
    import dgvmsg.msg
    cls = getattr(dgvmsg.msg, name)
    assert list(zip(cls._slot_types, cls.__slots__)) == dict(VENDOR_FIELDS, **OWN_FIELDS)[name]


def test_the_vendors_four_messages_and_ours() -> None:
    assert sorted(os.listdir(os.path.join(ROOT, "dgvmsg", "msg"))) == \
        sorted(n + ".msg" for n in dict(VENDOR_FIELDS, **OWN_FIELDS))


def test_runtime_code_runs_on_python_3_8() -> None:
    vermin = shutil.which("vermin") or os.path.join(ROOT, ".venv", "bin", "vermin")
    if not os.path.exists(vermin):
        pytest.skip("vermin is not installed (pip install vermin; make test has it)")
    out = subprocess.run([vermin, "--no-tips", "--eval-annotations", "--backport", "typing",
                          "--violations", "-t=3.8-", "mctrl_node", "scripts"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Analyzing" in out.stdout


def test_package_xml_names_the_vendor_package() -> None:
    root = ET.parse(os.path.join(ROOT, "package.xml")).getroot()
    assert root.get("format") == "3" and root.findtext("name") == "MCtrlNode"
    deps = {e.text for e in root if e.tag.endswith("depend")}
    assert {"dgvmsg", "rospy", "python3-serial"} <= deps
    msgs = ET.parse(os.path.join(ROOT, "dgvmsg", "package.xml")).getroot()
    assert msgs.findtext("name") == "dgvmsg"


def test_the_version_the_reports_say_is_package_xmls() -> None:
    from mctrl_node.version import VERSION
    root = ET.parse(os.path.join(ROOT, "package.xml")).getroot()
    assert VERSION == root.findtext("version")


#: An import's rosdep key where it is not the import's own name.
ROSDEP_KEYS = {"serial": "python3-serial", "yaml": "python3-yaml",
               "ruamel": "python3-ruamel.yaml", "numpy": "python3-numpy", "scipy": "python3-scipy",
               "matplotlib": "python3-matplotlib", "rospkg": "python3-rospkg"}
#: Imports no rosdep key stands for: plot reads a bag with rosbags where pip installed it
#: (Python >= 3.10), else with ROS 1's rosbag.
PIP_ONLY = ("rosbags",)
#: The generation of the code in each folder; the others' runs on both.
GENERATION = {"ros": "1", "ros_io": "1", "ros2": "2", "ros2_io": "2"}
#: Imports that exist on one generation only, whoever imports them (plot's ROS 1 bags).
ONE_GENERATION = {"rosbag": "1"}


def third_party_imports() -> Dict[str, Set[str]]:
    """Each module mctrl_node imports from outside it and the standard library (function
    level too), with the generations whose code imports it."""
    stdlib = set(getattr(sys, "stdlib_module_names", ()))
    out: Dict[str, Set[str]] = {}
    for folder, _, names in os.walk(os.path.join(ROOT, "mctrl_node")):
        part = os.path.relpath(folder, os.path.join(ROOT, "mctrl_node")).split(os.sep)[0]
        for name in (n for n in names if n.endswith(".py")):
            tree = ast.parse(open(os.path.join(folder, name), encoding="utf-8").read())
            for node in ast.walk(tree):
                found = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                         [node.module or ""] if isinstance(node, ast.ImportFrom) and
                         node.level == 0 else [])
                for top in (m.split(".")[0] for m in found):
                    if top not in stdlib and top not in ("mctrl_node", "__future__"):
                        gens = ONE_GENERATION.get(top, GENERATION.get(part, "12"))
                        out.setdefault(top, set()).update(gens)
    return out


def declared() -> Dict[str, Set[str]]:
    """Each run-time dependency of package.xml with the generations it is declared for."""
    out: Dict[str, Set[str]] = {}
    for dep in ET.parse(os.path.join(ROOT, "package.xml")).getroot():
        if dep.tag in ("depend", "exec_depend"):
            cond = dep.get("condition", "")
            gens = "1" if "!= 2" in cond else "2" if "== 2" in cond else "12"
            out.setdefault(dep.text or "", set()).update(gens)
    return out


@pytest.mark.skipif(sys.version_info < (3, 10), reason="needs sys.stdlib_module_names")
def test_every_runtime_import_is_declared_for_its_generation() -> None:
    have = declared()
    missing = ["{} ({}) for ROS {}".format(ROSDEP_KEYS.get(m, m), m, "/".join(sorted(gens)))
               for m, gens in sorted(third_party_imports().items()) if m not in PIP_ONLY
               and not gens <= have.get(ROSDEP_KEYS.get(m, m), set())]
    assert not missing, missing
    assert {"rospy", "rclpy", "numpy", "ruamel"} <= set(third_party_imports())  # it looked


def test_only_the_tools_draw() -> None:
    """matplotlib is declared for the tools' figures: the node and the emulator never
    import it (the report, plot's page and PNG are the tools')."""
    drawers = set()
    for folder, _, names in os.walk(os.path.join(ROOT, "mctrl_node")):
        for name in (n for n in names if n.endswith(".py")):
            path = os.path.join(folder, name)
            for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
                found = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                         [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
                if any(m.split(".")[0] == "matplotlib" for m in found):
                    drawers.add(os.path.relpath(path, ROOT))
    assert drawers == {os.path.join("mctrl_node", "tools", "drawing.py")}, drawers


def package_module(parts: List[str], root: str = ROOT) -> Optional[str]:
    """The file of mctrl_node module PARTS (a package's __init__) in ``root``, or None."""
    base = os.path.join(root, *parts)
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return path
    return None


def top_level_names(path: str) -> Set[str]:
    """The names a module binds at its top level (defs, classes, assignments, imports)."""
    names: Set[str] = set()
    for node in ast.parse(open(path, encoding="utf-8").read()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update((a.asname or a.name).split(".")[0] for a in node.names)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target]):
                names.update(n.id for n in ast.walk(target) if isinstance(n, ast.Name))
    return names


def broken_package_imports(root: str = ROOT) -> List[str]:
    """Each import of a mctrl_node module (function level too: the lazy ones run only
    when a command does) that names a module or a name the tree at ``root`` lacks."""
    bad = []
    for folder, _, files in os.walk(os.path.join(root, "mctrl_node")):
        here = os.path.relpath(folder, root).split(os.sep)
        for name in (n for n in files if n.endswith(".py")):
            path = os.path.join(folder, name)
            for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
                if not isinstance(node, ast.ImportFrom):
                    continue
                if node.level:
                    module = here[:len(here) - node.level + 1] + (node.module or "").split(".")
                elif (node.module or "").split(".")[0] == "mctrl_node":
                    module = (node.module or "").split(".")
                else:
                    continue
                module = [m for m in module if m]
                where = "{}:{}".format(os.path.relpath(path, root), node.lineno)
                target = package_module(module, root)
                if target is None:
                    bad.append("{} imports {}, which does not exist".format(
                        where, ".".join(module)))
                    continue
                for alias in node.names:
                    if (alias.name not in top_level_names(target)
                            and package_module(module + [alias.name], root) is None):
                        bad.append("{}: {} has no {}".format(where, ".".join(module), alias.name))
    return bad


def test_every_import_of_the_package_names_what_is_there() -> None:
    assert not broken_package_imports()


def test_the_import_check_sees_a_lazy_import_of_a_module_that_moved(tmp_path) -> None:
    """In a copy of the package: a stray module in the tree itself would be seen by the
    tests that walk it, run beside this one."""
    shutil.copytree(os.path.join(ROOT, "mctrl_node"), str(tmp_path / "mctrl_node"))
    stray = tmp_path / "mctrl_node" / "ros2_io" / "_stray_import_probe.py"
    stray.write_text("def client():\n    from .qos import COMMAND\n"
                     "    from ..core.chassis import NO_SUCH_FACT\n")
    found = broken_package_imports(str(tmp_path))
    assert any("_stray_import_probe.py:2 imports mctrl_node.ros2_io.qos" in b for b in found)
    assert any("_stray_import_probe.py:3: mctrl_node.core.chassis has no NO_SUCH_FACT" in b
               for b in found)


def test_missing_dgvmsg_link_gives_a_clear_cmake_error(tmp_path) -> None:
    src = tmp_path / "ws" / "src"
    pkg = src / "MCtrlNode"
    pkg.mkdir(parents=True)
    for entry in ("CMakeLists.txt", "package.xml", "setup.py", "mctrl_node", "scripts", "launch"):
        os.symlink(os.path.join(ROOT, entry), str(pkg / entry))
    env = dict(os.environ)
    # only the system's ROS: not the project's own workspace, where dgvmsg is built
    for var in ("CMAKE_PREFIX_PATH", "ROS_PACKAGE_PATH", "PYTHONPATH", "LD_LIBRARY_PATH",
                "PKG_CONFIG_PATH"):
        parts = [p for p in env.get(var, "").split(":")     # no workspace of this clone's
                 if p and not os.path.realpath(p).startswith(os.path.join(ROOT, "build"))]
        env[var] = ":".join(parts)
    out = subprocess.run(["catkin_make", "-C", str(tmp_path / "ws"),
                          "-DPYTHON_EXECUTABLE=/usr/bin/python3"],
                         cwd=str(tmp_path / "ws"), env=env, capture_output=True, text=True,
                         timeout=300)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "the message package 'dgvmsg' was not found" in text
    assert "ln -s {}/dgvmsg {}/dgvmsg".format(pkg, src) in text, text


def test_config_yaml_lists_every_parameter_with_its_default() -> None:
    import yaml

    from mctrl_node.core import settings
    with open(os.path.join(ROOT, "config", "mctrl.yaml")) as f:
        text = f.read()
    data = yaml.safe_load(text)
    want = {k: list(v) if isinstance(v, tuple) else v for k, v in settings.defaults().items()}
    assert set(data) == set(want)
    for name, value in want.items():
        assert data[name] == value, name
    # every parameter has a comment line above it
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line and not line.startswith("#"):
            assert lines[i - 1].startswith("# "), line


def test_ros1_parameter_table_lists_every_parameter() -> None:
    from mctrl_node.core import settings
    with open(os.path.join(ROOT, "docs", "ros1.md"), encoding="utf-8") as f:
        readme = f.read()
    missing = [n for n in settings.PARAM_NAMES if "`~{}`".format(n) not in readme]
    assert not missing, missing


def test_udev_rules_cover_what_the_readme_promises() -> None:
    with open(os.path.join(ROOT, "udev", "99-mctrl.rules")) as f:
        rules = [ln for ln in f.read().splitlines() if ln and not ln.startswith("#")]
    tty = [r for r in rules if 'SUBSYSTEM=="tty"' in r]
    assert tty and all('SYMLINK+="mctrl"' in r and 'GROUP="dialout"' in r and
                       'ENV{ID_MM_DEVICE_IGNORE}="1"' in r for r in tty)
    assert any('ATTR{latency_timer}="1"' in r and "ftdi_sio" in r for r in rules)
    for r in rules:   # every clause is KEY==value, KEY=value or KEY+=value
        for clause in r.split(", "):
            assert any(op in clause for op in ("==", "+=", "=")), clause
