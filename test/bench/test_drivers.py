"""The C++ twin's build: where it cannot be built, one line says why and what to install."""
from __future__ import annotations

import os
import shutil
from typing import Optional

import pytest

from helpers import bench_module

drivers = bench_module("drivers")
real_which = shutil.which


def without(tool: str):
    def which(name: str, *args, **kwargs) -> Optional[str]:
        return None if name == tool else real_which(name, *args, **kwargs)
    return which


@pytest.mark.parametrize("tool, reason", [
    ("g++", "no C++ compiler (apt-get install g++)"),
    ("pkg-config", "no pkg-config to find roscpp with (apt-get install pkg-config)"),
])
def test_a_missing_tool_is_named(monkeypatch, tmp_path, tool: str, reason: str) -> None:
    if tool != "g++" and real_which("g++") is None:
        pytest.skip("no g++ here: the compiler is the first thing missing")
    monkeypatch.setattr(drivers.shutil, "which", without(tool))
    assert drivers.build_twin(str(tmp_path)) == (None, reason)


def test_missing_headers_are_named(monkeypatch, tmp_path) -> None:
    if real_which("g++") is None or real_which("pkg-config") is None:
        pytest.skip("no g++ or pkg-config here: those are named first")
    monkeypatch.setenv("CMAKE_PREFIX_PATH", str(tmp_path))   # no dgvmsg (nor ros) in it
    binary, why = drivers.build_twin(str(tmp_path))
    assert binary is None
    want = ("no generated dgvmsg headers (build the workspace: make setup)"
            if os.path.exists("/usr/include/ros/ros.h")
            else "no roscpp headers (Debian: apt-get install libroscpp-dev)")
    assert why == want


def test_a_compile_error_is_one_line(monkeypatch, tmp_path) -> None:
    broken = tmp_path / "broken.cpp"
    broken.write_text("int main( {\n")
    monkeypatch.setattr(drivers, "TWIN_SOURCE", str(broken))
    binary, why = drivers.build_twin(str(tmp_path))
    assert binary is None
    if not why.startswith("the twin does not compile: "):
        pytest.skip("the twin cannot be built here: " + why)
    assert "\n" not in why and "error" in why


def test_every_drivers_python_is_byte_compiled_where_an_import_reads_it(monkeypatch,
                                                                          tmp_path) -> None:
    """The bench's environment writes no byte code (PYTHONDONTWRITEBYTECODE, as the tests
    run here too): the node's, the floors', the baseline's and the messages' modules are
    compiled before anything is timed, each where its import looks for it."""
    import importlib.machinery
    import importlib.util
    trees = ("here/mctrl_node/core", "here/bench", "base/mctrl_node", "msgs/dgvmsg")
    for tree in trees:
        (tmp_path / tree).mkdir(parents=True)
        (tmp_path / tree / "m.py").write_text("X = 1\n")
    monkeypatch.setattr(drivers, "ROOT", str(tmp_path / "here"))
    monkeypatch.setattr(drivers, "BASELINE", str(tmp_path / "base"))
    spec = importlib.machinery.ModuleSpec("dgvmsg", None, is_package=True)
    spec.submodule_search_locations = [str(tmp_path / "msgs" / "dgvmsg")]
    real_find = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: spec if name == "dgvmsg" else real_find(name, *a))
    drivers.byte_compile()
    for tree in trees:
        assert os.path.isfile(importlib.util.cache_from_source(str(tmp_path / tree / "m.py")))
