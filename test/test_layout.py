"""The house rules, checked: roles by subpackage, no ROS below the node, nothing that
points outside the repository, thin executables, small classes."""
from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from typing import Dict, Iterator, List, Set, Tuple

import pytest

from helpers import ROOT

#: Subpackages that must import and work without any ROS package.
ROS_FREE = ("mctrl_node.core", "mctrl_node.common", "mctrl_node.sim", "mctrl_node.tools")
EXECUTABLES = ["MCtrlNode", "mctrl-sim", "mctrl-tool", "mctrl-tour"]
MAX_CLASS_LINES = 200

BLOCK_ROS = r'''
import importlib.abc, pkgutil, sys
ROS = ("rospy", "rosgraph", "roslib", "genpy", "tf2_ros", "tf2_msgs", "diagnostic_updater",
       "dgvmsg", "rospkg", "rosbag")
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ROS or name.split(".")[0].endswith("_msgs"):
            raise ImportError("ROS module " + name + " imported")
sys.meta_path.insert(0, Block())
sys.path.insert(0, sys.argv[1])
import importlib
count = 0
for pkg_name in sys.argv[2:]:
    pkg = importlib.import_module(pkg_name)
    for info in pkgutil.walk_packages(pkg.__path__, pkg_name + "."):
        importlib.import_module(info.name)
        count += 1
print(count)
'''


def tracked_files() -> List[str]:
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    return [f for f in out.stdout.decode().split("\0") if f]


def test_core_sim_and_tools_import_without_ros() -> None:
    """Every module below these packages, found by walking them: no hand-made list."""
    out = subprocess.run([sys.executable, "-c", BLOCK_ROS, ROOT] + list(ROS_FREE),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) >= 20   # the walk found the modules (it cannot pass on nothing)


def test_sim_and_tools_use_only_public_names_of_the_core() -> None:
    private = re.compile(r"\b(protocol|link|command|keepalive|kinematics|odometry|settings|"
                         r"chassis|ctrlcmd|ramp)\._[a-z]|from \.\.core[\w.]* import .*\b_[a-z]")
    for sub in ("common", "sim", "tools", "ros", "ros2"):
        folder = os.path.join(ROOT, "mctrl_node", sub)
        for name in sorted(os.listdir(folder)):
            if name.endswith(".py"):
                text = open(os.path.join(folder, name), encoding="utf-8").read()
                assert not private.search(text), "{}/{}: {}".format(
                    sub, name, private.search(text).group(0))


#: What a clone must never point at: files outside it and the channel we work through.
#: (Spelled in pieces, so that this file does not contain what it looks for.)
SHARED = "shared" + "/"
VENDOR_NOTES = "VENDOR" + "_INTERFACE"
PROTOCOL_NOTES = "PROTOCOL" + ".md"
OUTSIDE = re.compile(re.escape(SHARED) + r"(spec|seed|hooks)|\.\./" + "shared|" + VENDOR_NOTES +
                     "|" + re.escape(PROTOCOL_NOTES) + r"|\bissue \"|\(issue \d|issue #\d|/" +
                     "work/")


def test_no_tracked_file_refers_outside_the_repository() -> None:
    hits = []
    for path in tracked_files():
        full = os.path.join(ROOT, path)
        if path.endswith(".bag") or not os.path.isfile(full):
            continue
        with open(full, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                if OUTSIDE.search(line):
                    hits.append("{}:{}: {}".format(path, number, line.strip()[:100]))
    assert not hits, "\n".join(hits)


def test_the_outside_pattern_catches_what_it_must() -> None:
    issue = "issue"
    for text in ("see " + SHARED + "spec/" + PROTOCOL_NOTES, VENDOR_NOTES + ".md",
                 "(" + issue + " 4)", "per " + issue + ' "Measured"', "../" + SHARED + "seed/x"):
        assert OUTSIDE.search(text), text
    assert not OUTSIDE.search("see docs/protocol.md, section 5.1")


def test_docs_referred_to_exist() -> None:
    for path in tracked_files():
        if path.endswith(".bag"):
            continue
        text = open(os.path.join(ROOT, path), encoding="utf-8", errors="replace").read()
        for ref in set(re.findall(r"docs/[\w-]+\.md", text)):
            assert os.path.isfile(os.path.join(ROOT, ref)), "{} names {}".format(path, ref)


def test_scripts_holds_only_the_installed_executables() -> None:
    assert sorted(os.listdir(os.path.join(ROOT, "scripts"))) == sorted(EXECUTABLES)
    for name in EXECUTABLES:
        text = open(os.path.join(ROOT, "scripts", name), encoding="utf-8").read()
        assert len(text.splitlines()) <= 10, name   # a shim; the code is in mctrl_node


@pytest.mark.parametrize("generation", ["1", "2"])
@pytest.mark.parametrize("name", EXECUTABLES)
def test_every_executable_answers_help_with_no_ros_running(name: str, generation: str) -> None:
    """--help prints the usage and exits 0 at once, whatever ROS is (not) there: no
    master to wait for (ROS_MASTER_URI names a port nobody listens on), no DDS."""
    env = dict(os.environ, ROS_VERSION=generation, ROS_MASTER_URI="http://127.0.0.1:9")
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", name), "--help"],
                         capture_output=True, text=True, timeout=30, cwd="/", env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: ") and name in out.stdout.splitlines()[0], out.stdout


def classes(tree: ast.AST) -> Iterator[Tuple[str, int]]:
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            yield node.name, node.end_lineno - node.lineno + 1


def test_no_class_of_the_runtime_code_is_over_200_lines() -> None:
    big = []
    for folder, _, names in os.walk(os.path.join(ROOT, "mctrl_node")):
        for name in names:
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                tree = ast.parse(open(path, encoding="utf-8").read())
                big += ["{}: {} ({} lines)".format(os.path.relpath(path, ROOT), cls, n)
                        for cls, n in classes(tree) if n > MAX_CLASS_LINES]
    assert not big, big


#: Each subpackage's layer: a module imports only from its own layer or those below
#: (function-level imports too). ``entry`` is above all: it hands the ROS side down.
LAYERS = {"imports": 0, "version": 0, "core": 0, "common": 1, "sim": 1, "tools": 2, "ros": 3,
          "ros2": 3, "ros_io": 3, "ros2_io": 3, "entry": 4, "__init__": 4}


def modules() -> Iterator[Tuple[str, str]]:
    """(dotted name, path) of every module of mctrl_node."""
    for folder, _, names in os.walk(os.path.join(ROOT, "mctrl_node")):
        for name in sorted(names):
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, ROOT)[:-3].replace(os.sep, ".")
                yield rel[:-len(".__init__")] if rel.endswith(".__init__") else rel, path


def imports_of(module: str, path: str) -> List[str]:
    """The mctrl_node modules (or packages) ``module`` imports, wherever in the file."""
    package = module if path.endswith("__init__.py") else module.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
        if isinstance(node, ast.ImportFrom):
            base = package.split(".")[:len(package.split(".")) - node.level + 1] \
                if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            for alias in node.names:
                full = target + "." + alias.name
                sub = os.path.join(ROOT, *full.split(".")) + ".py"
                out.append(full if os.path.exists(sub) else target)
        elif isinstance(node, ast.Import):
            out += [a.name for a in node.names]
    return [m for m in out if m.startswith("mctrl_node")]


def layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS[parts[1] if len(parts) > 1 else "__init__"]


def circles(graph: Dict[str, List[str]]) -> List[List[str]]:
    """Every import circle a depth-first walk of ``graph`` meets."""
    found: List[List[str]] = []
    state: Dict[str, int] = {}

    def visit(m: str, path: List[str]) -> None:
        state[m] = 1
        for t in graph.get(m, ()):
            if state.get(t) == 1:
                found.append(path[path.index(t):] + [t])
            elif t in graph and not state.get(t):
                visit(t, path + [t])
        state[m] = 2
    for m in graph:
        if not state.get(m):
            visit(m, [m])
    return found


def test_no_import_runs_up_a_layer_or_in_a_circle() -> None:
    graph = {m: imports_of(m, p) for m, p in modules()}
    up = ["{} -> {}".format(m, t) for m, ts in graph.items() for t in ts
          if layer(t) > layer(m)]
    assert not up, up
    assert not circles(graph), circles(graph)


def test_the_import_check_sees_an_upward_and_a_circular_import() -> None:
    here = os.path.join(ROOT, "mctrl_node", "sim", "mctrl_sim.py")
    seen = imports_of("mctrl_node.sim.mctrl_sim", here)
    assert "mctrl_node.sim.emulator" in seen and layer("mctrl_node.ros.node") > layer(seen[0])
    assert circles({"a": ["b"], "b": ["c"], "c": ["a"], "d": ["a"]}) == [["a", "b", "c", "a"]]
    assert circles({"a": ["b"], "b": [], "c": ["a", "b"]}) == []


def ros_lines(path: str) -> List[str]:
    """A module's code lines as the repeat check compares them: stripped, without blank
    lines, comments and imports."""
    out = []
    for line in open(path, encoding="utf-8"):
        text = line.strip()
        if text and not text.startswith(("#", "import ", "from ")):
            out.append(text)
    return out


def repeats(one: List[List[str]], two: List[List[str]], n: int = 6) -> List[Tuple[str, ...]]:
    """Runs of ``n`` lines found in a file of ``one`` and a file of ``two``."""
    def runs(files: List[List[str]]) -> set:
        return {tuple(lines[i:i + n]) for lines in files for i in range(len(lines) - n + 1)}
    return sorted(runs(one) & runs(two))


def test_no_run_of_six_lines_is_repeated_anywhere_in_the_package() -> None:
    """Any two modules of mctrl_node, or two places of one: code written twice is a
    fact with two owners."""
    files = {path: ros_lines(path) for _, path in modules()}
    twice = []
    paths = sorted(files)
    for i, a in enumerate(paths):
        within = [tuple(files[a][k:k + 6]) for k in range(len(files[a]) - 5)]
        twice += ["{}: {}".format(a, run) for run in set(within) if within.count(run) > 1]
        for b in paths[i + 1:]:
            twice += ["{} ~ {}: {}".format(a, b, run) for run in repeats([files[a]],
                                                                         [files[b]])]
    assert not twice, "\n".join(twice)
    six = ["a = {}".format(i) for i in range(6)]
    assert repeats([["x"] + six], [six + ["y"]]) == [tuple(six)]     # the check sees one


def test_the_development_tree_lists_every_module_with_one_line() -> None:
    text = open(os.path.join(ROOT, "docs", "development.md"), encoding="utf-8").read()
    tree = text.split("```\nmctrl_node/\n", 1)[1].split("\nscripts/", 1)[0]
    listed: Set[str] = set()
    folders: List[str] = []              # the folders above the line, by depth (2 spaces)
    for line in tree.splitlines():
        m = re.match(r"^( +)(\w+)/\s", line)
        if m:
            depth = len(m.group(1)) // 2
            folders = folders[:depth - 1] + [m.group(2)]
        m = re.match(r"^( +)(\w+\.py)\s+\S", line)
        if m:
            depth = len(m.group(1)) // 2
            listed.add("/".join(folders[:depth - 1] + [m.group(2)]))
    have = {os.path.relpath(p, os.path.join(ROOT, "mctrl_node")).replace(os.sep, "/")
            for _, p in modules() if not p.endswith("__init__.py")}
    assert listed == have, (sorted(have - listed), sorted(listed - have))
