"""A ROS master that answers slowly: a proxy on loopback that holds each answer of the
real master for a while, so that a node spends its start-up inside calls to it."""
from __future__ import annotations

import socket
import threading
import time

from mctrl_node.sim.harness import free_port


class SlowMaster:
    """``uri`` forwards to the master on ``port``, each answer ``delay`` s late."""

    def __init__(self, port: int, delay: float) -> None:
        self.port, self.delay = port, delay
        self._server = socket.create_server(("127.0.0.1", free_port()))
        self.uri = "http://127.0.0.1:{}/".format(self._server.getsockname()[1])
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._accept, name="slow-master", daemon=True)
        self._thread.start()

    def _accept(self) -> None:
        self._server.settimeout(0.2)
        while not self._stop.is_set():
            try:
                client, _ = self._server.accept()
            except socket.timeout:
                continue
            except OSError:
                return
            threading.Thread(target=self._serve, args=(client,), daemon=True).start()

    def _serve(self, client: socket.socket) -> None:
        with client, socket.create_connection(("127.0.0.1", self.port)) as master:
            threading.Thread(target=self._pump, args=(client, master, 0.0), daemon=True).start()
            self._pump(master, client, self.delay)

    def _pump(self, src: socket.socket, dst: socket.socket, delay: float) -> None:
        try:
            while True:
                data = src.recv(65536)
                if not data:
                    break
                time.sleep(delay)
                dst.sendall(data)
        except OSError:
            pass
        try:
            dst.shutdown(socket.SHUT_WR)
        except OSError:
            pass

    def close(self) -> None:
        self._stop.set()
        self._server.close()
        self._thread.join(2.0)
