"""jumpctl's daemon: `jumpctl up` keeps one client of its stack, discovered once, and answers
`jumpctl jump` through it over a Unix socket, as ros2cli's daemon answers `ros2` commands. A
new process's DDS discovery of the stack is most of what a call costs (bench/bench_jump_cli.py);
over the socket a call costs the Python start and the work. `jumpctl jump` asks the daemon
where one answers, and discovers the stack itself where none does (a stack started by
`ros2 launch`, by a script, or a daemon gone)."""

from __future__ import annotations

import argparse
import json
import os
import socket
import socketserver
import sys
import tempfile
import threading
from typing import Optional

# How long a client waits to connect to a daemon that has a socket file [s]: a live daemon
# accepts at once; a stale file (a daemon killed) is refused at once too.
CONNECT_TIMEOUT = 1.0  # [s]
READY_TIMEOUT = 30.0  # [s] for the daemon's client to discover the stack it serves


def socket_path(namespace: str) -> str:
    """The socket of the daemon of the stack in this ROS domain and `namespace`, this user's:
    in $XDG_RUNTIME_DIR (private to the user) where set, else the temporary folder."""
    domain = os.environ.get("ROS_DOMAIN_ID") or "0"
    name = namespace.strip("/").replace("/", ".") or "root"
    folder = os.environ.get("XDG_RUNTIME_DIR") or tempfile.gettempdir()
    return os.path.join(folder, f"jump-stack-{os.getuid()}-{domain}-{name}.sock")


def call(namespace: str, request: dict) -> Optional[dict]:
    """The daemon's answer to `request`, or None where no daemon answers for this stack."""
    path = socket_path(namespace)
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    conn.settimeout(CONNECT_TIMEOUT)
    try:
        conn.connect(path)
    except (FileNotFoundError, ConnectionRefusedError, socket.timeout):
        conn.close()
        return None
    with conn:
        conn.settimeout(None)  # a jump takes as long as it takes; the daemon bounds it
        conn.sendall(json.dumps(request).encode() + b"\n")
        with conn.makefile("rb") as answer:
            line = answer.readline()
    if not line:
        raise RuntimeError(f"the stack's jumpctl daemon ({path}) closed the connection "
                           "without an answer")
    return json.loads(line)


class Daemon:
    """Serves `jumpctl jump` calls for the stack in `namespace` until close(), one at a time,
    with one StackClient made ready before the socket opens."""

    def __init__(self, namespace: str) -> None:
        from jump_sim_pkg.client import StackClient
        self.path = socket_path(namespace)
        self._client = StackClient("jumpctl_daemon", namespace=namespace)
        self._one_at_a_time = threading.Lock()
        self._server: Optional[socketserver.UnixStreamServer] = None
        self._thread: Optional[threading.Thread] = None
        self._namespace = namespace

    def start(self) -> bool:
        """Open the socket once the client sees the stack; False (and nothing served) where
        it does not within READY_TIMEOUT or another daemon answers on the socket already."""
        if not self._client.stack_ready(READY_TIMEOUT):
            return False
        if os.path.exists(self.path):
            if call(self._namespace, {"command": "ping"}) is not None:
                return False  # a live daemon there: it serves its own stack
            os.unlink(self.path)  # left by a daemon that was killed
        daemon = self

        class Handler(socketserver.StreamRequestHandler):
            def handle(self) -> None:
                try:
                    request = json.loads(self.rfile.readline())
                except ValueError:
                    return
                answer = daemon.answer(request)
                self.wfile.write(json.dumps(answer).encode() + b"\n")

        self._server = socketserver.ThreadingUnixStreamServer(self.path, Handler)
        os.chmod(self.path, 0o600)
        self._thread = threading.Thread(target=self._server.serve_forever,
                                        name="jumpctl_daemon", daemon=True)
        self._thread.start()
        return True

    def answer(self, request: dict) -> dict:
        """A request's answer: {"exit", "report"}, {"refused"} or {"error"}."""
        from jump_sim_pkg import jumpctl
        if request.get("command") == "ping":
            return {"pong": True}
        if request.get("command") != "jump":
            return {"error": f"jumpctl daemon: unknown command {request.get('command')!r}"}
        args = argparse.Namespace(**request.get("args", {}))
        with self._one_at_a_time:
            try:
                status, report = jumpctl.run_jump_call(self._client, args)
            except jumpctl.Refused as error:
                return {"refused": str(error)}
            except Exception as error:  # noqa: BLE001 - the caller gets it, the daemon serves on
                return {"error": str(error) if isinstance(error, RuntimeError)
                        else f"jumpctl daemon: {type(error).__name__}: {error}"}
        print(f"jumpctl daemon: jump of design {report['design']['design_id']}, exit {status}",
              file=sys.stderr, flush=True)
        return {"exit": status, "report": report}

    def close(self) -> None:
        if self._server is not None:
            self._server.shutdown()
            self._server.server_close()
            try:
                os.unlink(self.path)
            except FileNotFoundError:
                pass
        self._client.close()
