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
import stat
import struct
import sys
import tempfile
import threading
from typing import Optional

# How long a client waits to connect to a daemon that has a socket file [s]: a live daemon
# accepts at once; a stale file (a daemon killed) is refused at once too.
CONNECT_TIMEOUT = 1.0  # [s]
# How long a client waits for an answer [s]: the jump's own bound (StackClient.simulate,
# 600 s) and the verdict's, with room.
ANSWER_TIMEOUT = 660.0  # [s]
REQUEST_TIMEOUT = 5.0  # [s] the daemon waits this long for a connection's request line
READY_TIMEOUT = 30.0  # [s] for the daemon's client to discover the stack it serves


def _private_folder() -> Optional[str]:
    """This user's folder for the sockets, made if need be: $XDG_RUNTIME_DIR/jump-stack or
    TMPDIR/jump-stack-UID, mode 0700. None where it is not this user's alone: another user
    could then answer in the daemon's place."""
    base = os.environ.get("XDG_RUNTIME_DIR")
    folder = (os.path.join(base, "jump-stack") if base
              else os.path.join(tempfile.gettempdir(), f"jump-stack-{os.getuid()}"))
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
        info = os.lstat(folder)
    except OSError:
        return None
    if (not stat.S_ISDIR(info.st_mode) or info.st_uid != os.getuid()
            or info.st_mode & 0o077):
        return None
    return folder


def socket_path(namespace: str) -> Optional[str]:
    """The socket of the daemon of the stack in this ROS domain and `namespace`, in this
    user's private folder (None where there is none). Namespace characters are letters,
    digits, _ and /: `%` for `/` keeps every namespace's name its own."""
    folder = _private_folder()
    if folder is None:
        return None
    domain = os.environ.get("ROS_DOMAIN_ID") or "0"
    return os.path.join(folder, f"{domain}{namespace.rstrip('/').replace('/', '%')}.sock")


def _same_user(conn: socket.socket) -> bool:
    """Whether the process at the other end of a Unix socket is this user's (SO_PEERCRED)."""
    pid, uid, gid = struct.unpack("3i", conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED,
                                                        struct.calcsize("3i")))
    return uid == os.getuid()


def call(namespace: str, request: dict, on_feedback=None) -> Optional[dict]:
    """The daemon's answer to `request`, or None where no daemon of this user answers for this
    stack (no socket, a stale one, a path too long, a folder not private). A jump's feedback
    comes first, a {"feedback": state} line each, for on_feedback(state) if given."""
    path = socket_path(namespace)
    if path is None:
        return None
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    conn.settimeout(CONNECT_TIMEOUT)
    try:
        conn.connect(path)
        if not _same_user(conn):
            conn.close()
            return None
    except OSError:  # none there, a stale file, a timeout, a path too long for AF_UNIX
        conn.close()
        return None
    with conn:
        conn.settimeout(ANSWER_TIMEOUT)
        try:
            conn.sendall(json.dumps(request).encode() + b"\n")
            with conn.makefile("rb") as answer:
                while True:
                    line = answer.readline()
                    news = json.loads(line) if line else None
                    if not (isinstance(news, dict) and "feedback" in news):
                        break
                    if on_feedback is not None:
                        on_feedback(news["feedback"])
        except OSError as error:
            raise RuntimeError(f"the stack's jumpctl daemon ({path}): {error}") from None
    if news is None:
        raise RuntimeError(f"the stack's jumpctl daemon ({path}) closed the connection "
                           "without an answer")
    return news


class Daemon:
    """Serves `jumpctl jump` calls for the stack in `namespace` until close(), one at a time,
    with one StackClient made ready before the socket opens."""

    def __init__(self, namespace: str) -> None:
        from jump_sim_pkg.client import StackClient
        self.path = socket_path(namespace)
        # signals stay the launcher's: a Ctrl-C stops the stack, which closes the daemon
        self._client = StackClient("jumpctl_daemon", namespace=namespace, handle_signals=False)
        self._one_at_a_time = threading.Lock()
        self._server: Optional[socketserver.UnixStreamServer] = None
        self._thread: Optional[threading.Thread] = None
        self._namespace = namespace

    def start(self) -> str:
        """Open the socket once the client sees the stack; "" when it serves, else why not
        (nothing is served then, and jumpctl discovers the stack itself)."""
        if self.path is None:
            return "no private folder for its socket"
        if not self._client.stack_ready(READY_TIMEOUT):
            return f"its client did not see the stack within {READY_TIMEOUT:g} s"
        try:
            if os.path.exists(self.path):
                if call(self._namespace, {"command": "ping"}) is not None:
                    return f"another daemon answers on {self.path}"
                os.unlink(self.path)  # left by a daemon that was killed
            daemon = self

            class Handler(socketserver.StreamRequestHandler):
                def handle(self) -> None:
                    if not _same_user(self.connection):
                        return
                    self.connection.settimeout(REQUEST_TIMEOUT)
                    try:
                        request = json.loads(self.rfile.readline())
                    except (OSError, ValueError):
                        return
                    self.connection.settimeout(None)
                    # feedback comes on the client's executor thread, the answer on this one
                    writing, answered = threading.Lock(), [False]

                    def send(news: dict, last: bool = False) -> None:
                        with writing:
                            if answered[0]:
                                return  # a feedback message late after the result
                            answered[0] = last
                            try:
                                self.wfile.write(json.dumps(news).encode() + b"\n")
                            except OSError:
                                pass  # the caller has gone (a Ctrl-C): nobody to answer

                    send(daemon.answer(request, lambda state: send({"feedback": state}))
                         if isinstance(request, dict)
                         else {"error": "jumpctl daemon: a request is a JSON object"}, True)

            class Server(socketserver.ThreadingUnixStreamServer):
                daemon_threads = True  # close() does not wait for a caller's connection
                block_on_close = False

            old_mask = os.umask(0o177)  # the socket is 0600 from the start
            try:
                self._server = Server(self.path, Handler)
            finally:
                os.umask(old_mask)
        except OSError as error:  # a path too long for AF_UNIX, say
            return f"its socket {self.path}: {error}"
        self._thread = threading.Thread(target=self._server.serve_forever,
                                        name="jumpctl_daemon", daemon=True)
        self._thread.start()
        return ""

    def answer(self, request: dict, on_state=None) -> dict:
        """A request's answer: {"exit", "report"}, {"refused"} or {"error"}; on_state(state
        dict) gets a jump's feedback as it runs."""
        from jump_sim_pkg import jumpctl
        if request.get("command") == "ping":
            return {"pong": True}
        if request.get("command") != "jump":
            return {"error": f"jumpctl daemon: unknown command {request.get('command')!r}"}
        if not isinstance(request.get("args"), dict):
            return {"error": "jumpctl daemon: a jump request has its args as a JSON object"}
        args = argparse.Namespace(**request["args"])
        with self._one_at_a_time:
            try:
                status, report = jumpctl.run_jump_call(self._client, args, on_state)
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
