"""Say why an import failed: a module that is not installed, or one that is and does not
load.

The two want different fixes. A missing module is installed; a module that is there but
fails as it loads is most often built against another numpy than the one found first
(pip's numpy 2 in front of a system matplotlib built for numpy 1), and installing it
again changes nothing. The standard library only (and ``core.faults``, which is too):
``entry`` uses it before anything else can be imported.
"""
from __future__ import annotations

import importlib.util
import os
import sys
from typing import Optional

from .core.faults import one_line

# The one package whose second copy breaks the others' compiled parts ...
ABI_ROOT = "numpy"
# ... and what the errors of a module built for another numpy say.
ABI_SIGNS = ("_ARRAY_API", "numpy", "multiarray")


def top_name(err: BaseException) -> str:
    """The top-level package an ImportError names, or '' where it names none."""
    return (getattr(err, "name", None) or "").split(".")[0]


def is_missing(err: BaseException) -> bool:
    """Whether ``err``, raised by an import, says a module is not installed (the one
    imported or one it needs), as opposed to one that is there and broke."""
    return isinstance(err, ModuleNotFoundError) and bool(top_name(err)) and \
        importlib.util.find_spec(top_name(err)) is None


def where(module: str) -> Optional[str]:
    """The folder (or file) ``module`` would load from, or None where it is not found."""
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    if spec.submodule_search_locations:
        return list(spec.submodule_search_locations)[0]
    return spec.origin


def abi_hint(broken: str, line: str) -> str:
    """What to say of numpy when ``broken`` fails to load beside it with ``line``, an
    error of numpy's binary interface: its version and place, when it is loaded from
    another folder than ``broken``."""
    if not any(sign in line for sign in ABI_SIGNS):
        return ""
    numpy = sys.modules.get(ABI_ROOT)
    numpy_at = where(ABI_ROOT) if broken != ABI_ROOT else None
    broken_at = where(broken)
    if numpy is None or numpy_at is None or broken_at is None:
        return ""
    if os.path.dirname(numpy_at) == os.path.dirname(broken_at):
        return ""
    return ("; it finds numpy {} in {} first, and {} was most likely built for another "
            "numpy: take numpy, scipy and matplotlib from one source (the system's "
            "packages, or pip for all three)".format(
                getattr(numpy, "__version__", "?"), os.path.dirname(numpy_at), broken))


def explain(err: BaseException, wanted: str, install: str) -> str:
    """One sentence for a failed ``import wanted``: what to install when it is missing,
    what broke and where when it is there."""
    if is_missing(err):
        missing = top_name(err)
        if missing == wanted.split(".")[0]:
            return "{} is not installed: {}".format(missing, install)
        return "{} needs {}, which is not installed".format(wanted, missing)
    top = wanted.split(".")[0]
    line = one_line(err)
    return "{} is installed ({}) but does not load: {}{}".format(
        top, where(top) or "?", line, abi_hint(top, line))
