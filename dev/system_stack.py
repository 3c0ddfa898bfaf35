"""The test venv's compiled stack: pins from the system, and a check that it loads.

``python3 dev/system_stack.py``, run on the interpreter the venv is made from, prints a
pip constraint ``name==version`` for each package of the stack that interpreter already
has (Debian's numpy, scipy, matplotlib, ...), so that pip, installing the test
requirements, keeps them and adds only what is missing: never a second numpy in front of
a matplotlib built for the first. ``--check``, run in the venv, imports what the tools
import and says in one line each what does not load, and why (``mctrl_node.imports``).
"""
import argparse
import os
import sys
from typing import Iterator, List, Tuple

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from mctrl_node import imports  # noqa: E402  (after the path: dev/ is not a package)

# numpy and what is built against its ABI or sits under matplotlib, with the YAML
# libraries package.xml also takes from the system.
STACK = ("numpy", "scipy", "matplotlib", "contourpy", "kiwisolver", "Pillow",
         "ruamel.yaml", "ruamel.yaml.clib", "PyYAML")
# What the tools and the tests import of it: module, how to install it when missing.
USED: Tuple[Tuple[str, str], ...] = (
    ("numpy", "python3-numpy (apt) or numpy (pip)"),
    ("scipy.optimize", "python3-scipy (apt) or scipy (pip)"),
    ("scipy.stats", "python3-scipy (apt) or scipy (pip)"),
    ("matplotlib.pyplot", "python3-matplotlib (apt) or matplotlib (pip)"),
    ("ruamel.yaml", "python3-ruamel.yaml (apt) or ruamel.yaml (pip)"),
)


def pins() -> Iterator[str]:
    """``name==version`` for each package of STACK this interpreter has."""
    from importlib import metadata  # Python 3.8 has it
    for name in STACK:
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
        yield "{}=={}".format(name, version)


def broken() -> List[str]:
    """One line for each module of USED that does not import here."""
    import importlib
    os.environ.setdefault("MPLBACKEND", "Agg")
    out = []
    for module, install in USED:
        try:
            importlib.import_module(module)
        except (ImportError, AttributeError) as err:   # AttributeError: numpy's ABI check
            out.append("{}: {}".format(module, imports.explain(err, module, install)))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="import what the tools use; exit 1 naming what does not load")
    args = parser.parse_args()
    if not args.check:
        print("\n".join(pins()))
        return 0
    failures = broken()
    for line in failures:
        print("system_stack: {} ({})".format(line, sys.executable), file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
