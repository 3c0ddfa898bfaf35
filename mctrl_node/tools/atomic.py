"""A file written whole or not at all: the text goes to a file beside the target and is
renamed over it, so a reader (or a crash) never sees half of it. No ROS here."""
from __future__ import annotations

import os
import tempfile


def write_beside(path: str, text: str) -> None:
    """``text`` into ``path`` by a rename; the old file's permissions are kept (a new
    file gets the umask's), and the old file stays whole until the rename."""
    path = os.path.abspath(path)
    folder = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        if os.path.exists(path):
            os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
