"""A headless X display for tests: Xvfb with its screen in a file, read as pixels.

``Xvfb -fbdir`` keeps the screen as an XWD image in a file, so a test reads what a
window drew without any screenshot tool; ``png`` writes it for a person to look at.
"""
from __future__ import annotations

import os
import struct
import subprocess
import zlib
from typing import List, Optional, Tuple

from helpers import wait_until

RGB = Tuple[int, int, int]
WIDTH, HEIGHT = 1024, 720
XWD_HEADER_WORDS = 25


class Display:
    """An Xvfb server on a free display number; ``with`` starts and stops it."""

    def __init__(self, workdir: str, size: Tuple[int, int] = (WIDTH, HEIGHT)) -> None:
        self.workdir = workdir
        self.size = size
        self.proc: Optional["subprocess.Popen[bytes]"] = None
        self.name = ""

    def __enter__(self) -> "Display":
        os.makedirs(self.workdir, exist_ok=True)
        read, write = os.pipe()
        # -displayfd: the server picks a free display and says which
        self.proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write), "-screen", "0",
             "{}x{}x24".format(*self.size), "-fbdir", self.workdir, "-nolisten", "tcp"],
            pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write)
        with os.fdopen(read) as f:
            number = f.readline().strip()
        if not number:
            raise RuntimeError("Xvfb did not start")
        self.name = ":" + number
        assert wait_until(lambda: os.path.exists(self.framebuffer), 10.0)
        return self

    @property
    def framebuffer(self) -> str:
        return os.path.join(self.workdir, "Xvfb_screen0")

    def pixels(self) -> "Image":
        with open(self.framebuffer, "rb") as f:
            return Image.from_xwd(f.read())

    def __exit__(self, *exc: object) -> None:
        if self.proc is not None:
            self.proc.terminate()
            self.proc.wait(10)


class Image:
    """Rows of RGB pixels."""

    def __init__(self, width: int, height: int, rows: List[List[RGB]]) -> None:
        self.width, self.height, self.rows = width, height, rows

    @classmethod
    def from_xwd(cls, data: bytes) -> "Image":
        """A 24-bit TrueColor XWD image (what Xvfb keeps), 32 bits per pixel."""
        words = struct.unpack(">{}I".format(XWD_HEADER_WORDS), data[:4 * XWD_HEADER_WORDS])
        header_size, width, height = words[0], words[4], words[5]
        bits_per_pixel, bytes_per_line, ncolors = words[11], words[12], words[19]
        if bits_per_pixel != 32:
            raise ValueError("expected 32 bits per pixel, got {}".format(bits_per_pixel))
        start = header_size + 12 * ncolors
        rows = []
        for y in range(height):
            line = data[start + y * bytes_per_line:start + y * bytes_per_line + 4 * width]
            rows.append([(line[i + 2], line[i + 1], line[i]) for i in range(0, len(line), 4)])
        return cls(width, height, rows)

    def count(self, near: RGB, tolerance: int = 40) -> int:
        """Pixels within ``tolerance`` of ``near`` on every channel."""
        return sum(1 for row in self.rows for p in row
                   if all(abs(a - b) <= tolerance for a, b in zip(p, near)))

    def png(self, path: str) -> None:
        raw = b"".join(b"\x00" + bytes(c for p in row for c in p) for row in self.rows)

        def chunk(kind: bytes, body: bytes) -> bytes:
            return (struct.pack(">I", len(body)) + kind + body
                    + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n"
                    + chunk(b"IHDR", struct.pack(">IIBBBBB", self.width, self.height,
                                                 8, 2, 0, 0, 0))
                    + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
