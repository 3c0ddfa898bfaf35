"""A real browser for the tests: Debian's Chromium, headless, driven over its DevTools
protocol on a pipe (``--remote-debugging-pipe``: fd 3 in, fd 4 out, each message JSON
ended by a NUL), so no port is opened and no driver package is needed.

A page is opened from a file; the browser records every request the page makes, every
console message and every uncaught exception, answers JavaScript expressions, and
takes a screenshot.
"""
from __future__ import annotations

import base64
import fcntl
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time
from typing import Any, Dict, List, Optional

#: Where Debian puts it (package chromium); `make setup` installs it.
CHROMIUM = "chromium"
#: The flags of a browser that talks to nobody: no sync, no updates, no field trials.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--disable-default-apps", "--mute-audio",
         "--remote-debugging-pipe"]


def missing() -> Optional[str]:
    """None when the browser is here, else the one line a skip says."""
    if shutil.which(CHROMIUM) is None:
        return "no chromium on PATH: make setup installs it (apt install chromium)"
    return None


def on_fds_3_and_4(reads: int, writes: int) -> None:
    """In the child before exec: ``reads`` as fd 3 and ``writes`` as fd 4 (each first
    moved above 9, so neither is overwritten by the other's move)."""
    high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (reads, writes)]
    os.dup2(high[0], 3)
    os.dup2(high[1], 4)


class Page:
    """What one page did as it loaded, and how to ask it more."""

    def __init__(self, browser: "Chromium", session: str, url: str) -> None:
        self.browser = browser
        self.session = session
        self.url = url
        self.requests: List[str] = []
        self.console: List[str] = []
        self.errors: List[str] = []
        self.loaded = threading.Event()

    def evaluate(self, expression: str) -> Any:
        """The expression's value in the page (JSON-able)."""
        got = self.browser.call("Runtime.evaluate", {"expression": expression,
                                                     "returnByValue": True}, self.session)
        if "exceptionDetails" in got:
            raise AssertionError("{}: {}".format(expression, got["exceptionDetails"]))
        return got["result"].get("value")

    def screenshot(self) -> bytes:
        """The whole page as a PNG."""
        size = self.evaluate("[document.documentElement.scrollWidth, "
                             "document.documentElement.scrollHeight]")
        self.browser.call("Emulation.setDeviceMetricsOverride",
                          {"width": size[0], "height": size[1], "deviceScaleFactor": 1,
                           "mobile": False}, self.session)
        got = self.browser.call("Page.captureScreenshot", {"format": "png"}, self.session)
        return base64.b64decode(got["data"])


class Chromium:
    """One headless Chromium of the test's own (a fresh profile), closed at the end."""

    def __init__(self, timeout: float = 30.0) -> None:
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="mctrl-chromium-")
        to_browser, self._out = os.pipe()
        self._in, from_browser = os.pipe()
        # the child reads commands on fd 3 and writes answers on fd 4
        self.proc = subprocess.Popen(
            [CHROMIUM] + FLAGS + ["--user-data-dir=" + self.profile, "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            pass_fds=(3, 4), preexec_fn=lambda: on_fds_3_and_4(to_browser, from_browser),
            start_new_session=True)
        os.close(to_browser)
        os.close(from_browser)
        self._next = 0
        self._answers: Dict[int, Dict[str, Any]] = {}
        self._pages: Dict[str, Page] = {}
        self._lock = threading.Condition()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def __enter__(self) -> "Chromium":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        try:
            self.call("Browser.close", {}, timeout=5.0)
        except (AssertionError, OSError):
            pass
        try:
            self.proc.wait(10.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(10.0)
        for fd in (self._in, self._out):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)

    def call(self, method: str, params: Dict[str, Any], session: Optional[str] = None,
             timeout: Optional[float] = None) -> Dict[str, Any]:
        """Send one command and wait for its answer."""
        with self._lock:
            self._next += 1
            ident = self._next
        message: Dict[str, Any] = {"id": ident, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._out, json.dumps(message).encode() + b"\0")
        until = time.monotonic() + (timeout or self.timeout)
        with self._lock:
            while ident not in self._answers:
                left = until - time.monotonic()
                if left <= 0 or not self._reader.is_alive():
                    raise AssertionError("chromium did not answer {}".format(method))
                self._lock.wait(left)
            answer = self._answers.pop(ident)
        if "error" in answer:
            raise AssertionError("{}: {}".format(method, answer["error"]))
        return answer.get("result", {})

    def _read(self) -> None:
        buffer = b""
        while True:
            try:
                chunk = os.read(self._in, 65536)
            except OSError:
                chunk = b""
            if not chunk:
                with self._lock:
                    self._lock.notify_all()
                return
            buffer += chunk
            while b"\0" in buffer:
                raw, buffer = buffer.split(b"\0", 1)
                self._dispatch(json.loads(raw.decode()))

    def _dispatch(self, message: Dict[str, Any]) -> None:
        if "id" in message:
            with self._lock:
                self._answers[message["id"]] = message
                self._lock.notify_all()
            return
        page = self._pages.get(message.get("sessionId", ""))
        if page is None:
            return
        method, params = message.get("method"), message.get("params", {})
        if method == "Network.requestWillBeSent":
            page.requests.append(params["request"]["url"])
        elif method == "Runtime.consoleAPICalled":
            page.console.append("{}: {}".format(params["type"], " ".join(
                str(a.get("value", a.get("description", ""))) for a in params["args"])))
        elif method == "Runtime.exceptionThrown":
            page.errors.append(json.dumps(params["exceptionDetails"]))
        elif method == "Log.entryAdded":
            entry = params["entry"]
            if entry["level"] in ("error", "warning"):
                page.console.append("{}: {} {}".format(entry["level"], entry.get("text"),
                                                       entry.get("url", "")))
        elif method == "Page.loadEventFired":
            page.loaded.set()

    def open(self, path: str) -> Page:
        """The file at ``path`` loaded in a new tab, with everything it did meanwhile."""
        url = "file://" + os.path.abspath(path)
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target,
                                                      "flatten": True})["sessionId"]
        page = Page(self, session, url)
        self._pages[session] = page
        for domain in ("Page", "Network", "Runtime", "Log"):
            self.call(domain + ".enable", {}, session)
        self.call("Page.navigate", {"url": url}, session)
        if not page.loaded.wait(self.timeout):
            raise AssertionError("{} did not load in {:.0f} s".format(url, self.timeout))
        return page
