"""An import that failed: missing, or there and broken (mctrl_node/imports.py), as the
tools, the entry shims and the set-up's check (dev/system_stack.py) say it."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Iterator

import pytest

from helpers import ROOT
from mctrl_node import entry, imports
from mctrl_node.tools import plot

# What numpy 2 raises in a module built for numpy 1 (the failure of issue 37).
ABI_ERROR = 'raise AttributeError("_ARRAY_API not found")\n'


def package(root: Path, name: str, body: str) -> Path:
    """A package ``name`` under ``root`` whose __init__ is ``body``."""
    folder = root / "site-packages" / name
    folder.mkdir(parents=True)
    (folder / "__init__.py").write_text(body)
    return folder.parent


@pytest.fixture
def fake_site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A folder first on sys.path, for packages made by the test; forgets the modules
    loaded from it (and only those: a second numpy import warns)."""
    site = tmp_path / "site-packages"
    site.mkdir()
    monkeypatch.syspath_prepend(str(site))
    yield tmp_path
    for name, module in list(sys.modules.items()):
        if str(getattr(module, "__file__", None) or "").startswith(str(site)):
            del sys.modules[name]


def failure(module: str) -> BaseException:
    """What importing ``module`` raises."""
    import importlib
    with pytest.raises((ImportError, AttributeError)) as info:
        importlib.import_module(module)
    return info.value


def test_a_missing_module_is_told_to_be_installed(fake_site: Path) -> None:
    err = failure("mctrl_no_such_module")
    assert imports.is_missing(err)
    assert imports.explain(err, "mctrl_no_such_module", "apt install it") == \
        "mctrl_no_such_module is not installed: apt install it"


def test_a_missing_dependency_is_named(fake_site: Path) -> None:
    package(fake_site, "mctrl_needs", "import mctrl_not_there\n")
    err = failure("mctrl_needs")
    assert imports.is_missing(err)
    assert imports.explain(err, "mctrl_needs", "x") == \
        "mctrl_needs needs mctrl_not_there, which is not installed"


def test_an_installed_module_that_breaks_is_not_told_to_be_installed(fake_site: Path) -> None:
    site = package(fake_site, "mctrl_broken", ABI_ERROR)
    err = failure("mctrl_broken")
    assert not imports.is_missing(err)
    said = imports.explain(err, "mctrl_broken", "pip install mctrl_broken")
    assert said.startswith("mctrl_broken is installed ({}) but does not load: ".format(
        site / "mctrl_broken"))
    assert "AttributeError: _ARRAY_API not found" in said and "pip install" not in said


def test_a_module_inside_that_is_missing_is_not_the_packages_absence(fake_site: Path) -> None:
    """A package whose own compiled part is gone is installed, and broken."""
    package(fake_site, "mctrl_half", "from . import _compiled\n")
    err = failure("mctrl_half")
    assert not imports.is_missing(err)
    assert "mctrl_half is installed" in imports.explain(err, "mctrl_half", "x")


def test_a_broken_module_beside_another_numpy_names_that_numpy(fake_site: Path) -> None:
    numpy = pytest.importorskip("numpy")
    site = package(fake_site, "mctrl_built_for_numpy1", ABI_ERROR)
    said = imports.explain(failure("mctrl_built_for_numpy1"), "mctrl_built_for_numpy1", "x")
    assert "it finds numpy {} in {} first".format(
        numpy.__version__, os.path.dirname(os.path.dirname(numpy.__file__))) in said
    assert str(site) not in os.path.dirname(numpy.__file__)
    assert "take numpy, scipy and matplotlib from one source" in said


def test_plot_says_matplotlib_is_broken_not_missing(fake_site: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    package(fake_site, "matplotlib", ABI_ERROR)
    monkeypatch.setattr(plot, "_load", lambda path, topics: {topics[0]: [(0.0, None)]})
    with pytest.raises(plot.PlotError) as info:
        plot.plot_bag("run.bag", str(fake_site / "run.png"))
    said = str(info.value)
    assert "matplotlib is installed" in said and "_ARRAY_API not found" in said
    assert "pip install matplotlib" not in said


def test_plot_says_what_installs_a_missing_matplotlib(fake_site: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)   # import raises ModuleNotFoundError
    monkeypatch.setattr(imports.importlib.util, "find_spec", lambda name: None)
    monkeypatch.setattr(plot, "_load", lambda path, topics: {topics[0]: [(0.0, None)]})
    with pytest.raises(plot.PlotError, match="matplotlib is not installed: apt install "
                                             "python3-matplotlib"):
        plot.plot_bag("run.bag", str(fake_site / "run.png"))


def test_a_command_whose_dependency_breaks_says_so_in_one_line(fake_site: Path) -> None:
    package(fake_site, "mctrl_dep", ABI_ERROR)
    (fake_site / "site-packages" / "mctrl_cmd.py").write_text("import mctrl_dep\n")
    with pytest.raises(SystemExit) as info:
        entry.run("mctrl-x", "mctrl_cmd")
    said = str(info.value.code)
    assert said.startswith("mctrl-x: cannot import mctrl_cmd with ")
    assert "mctrl_dep is installed" in said and "_ARRAY_API not found" in said


def test_our_own_attribute_error_is_not_blamed_on_the_installation(tmp_path: Path,
                                                                   monkeypatch) -> None:
    (tmp_path / "mctrl_own_bug.py").write_text("import os\nos.no_such_name\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(AttributeError, match="no_such_name"):
        entry.run("mctrl-x", "mctrl_own_bug")
    sys.modules.pop("mctrl_own_bug", None)


def stack(*args: str, env_path: str = "") -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=env_path) if env_path else None
    return subprocess.run([sys.executable, os.path.join(ROOT, "dev", "system_stack.py"), *args],
                          capture_output=True, text=True, timeout=120, env=env)


def test_the_set_up_pins_the_numpy_it_sees() -> None:
    numpy = pytest.importorskip("numpy")
    out = stack()
    assert out.returncode == 0, out.stderr
    assert "numpy=={}".format(numpy.__version__) in out.stdout.splitlines()


def test_the_set_up_check_passes_here_and_names_a_broken_stack(tmp_path: Path) -> None:
    assert stack("--check").returncode == 0, stack("--check").stderr
    site = package(tmp_path, "matplotlib", textwrap.dedent(ABI_ERROR))
    out = stack("--check", env_path=str(site))
    assert out.returncode == 1
    assert "matplotlib.pyplot: matplotlib is installed ({}) but does not load".format(
        site / "matplotlib") in out.stderr
