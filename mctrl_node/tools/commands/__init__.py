"""``mctrl-tool``'s subcommands, one a module: each ``register(sub, parents)`` adds its
parser (on the shared parents of ``tools.cli``) with its ``run`` as ``fn``."""
from __future__ import annotations

from . import (
               calibrate,
               capture,
               commission,
               controllers,
               decode,
               drive,
               encode,
               monitor,
               panel,
               plot,
               report,
               stop,
               urdf,
)

#: In the order ``mctrl-tool --help`` lists them.
COMMANDS = (monitor, drive, stop, decode, panel, capture, encode, plot, urdf, controllers,
            commission, calibrate, report)
