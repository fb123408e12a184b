"""jumpctl's daemon: `jumpctl up` keeps one client of its stack, discovered once, and answers
`jumpctl jump` through it over a Unix socket, as ros2cli's daemon answers `ros2` commands. A
new process's DDS discovery of the stack is most of what a call costs (bench/bench_jump_cli.py);
over the socket a call costs the Python start and the work. `jumpctl jump` asks the daemon
where one answers, and discovers the stack itself where none does (a stack started by
`ros2 launch`, by a script, or a daemon gone)."""

from __future__ import annotations

import contextlib
import json
import os
import queue
import signal
import socket
import socketserver
import stat
import struct
import sys
import tempfile
import threading
from typing import Optional

from jump_design_pkg.errors import Refused

# How long a client waits to connect to a daemon that has a socket file [s]: a live daemon
# accepts at once; a stale file (a daemon killed) is refused at once too.
CONNECT_TIMEOUT = 1.0  # [s]
# A daemon greets each connection first, and its caller sends the request only then: a daemon
# stopped (SIGSTOP) still has its connections accepted by the kernel, and says nothing. Its
# caller gives up on the greeting after this long [s], having sent nothing (so the daemon, if
# it resumes, runs nothing), and finds the stack itself.
HELLO_TIMEOUT = 10.0  # [s]
# While a call runs the daemon writes a line at least this often [s] (an "alive" line when
# there is no feedback), and its caller gives up after SILENCE_TIMEOUT without one: a daemon
# stopped mid-call is said so of, not waited on for the jump's own bound (600 s).
HEARTBEAT = 2.0  # [s]
SILENCE_TIMEOUT = 30.0  # [s]
REQUEST_TIMEOUT = 5.0  # [s] the daemon waits this long for a connection's request line
# A write to a caller that has stopped reading gives up after this long [s]; the caller, if
# it reads again, finds its answer missing (a line cut short counts as none) and says so.
WRITE_TIMEOUT = 30.0  # [s]
# Feedback lines queued for a caller at most: some 10 s of a paced run's.
FEEDBACK_HELD = 100  # [lines]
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
    user's private folder (None where there is none). The namespace is taken as
    jump_stack_pkg.client.full_namespace writes it (`a/b`, `/a/b/` are `/a/b`, `` the root),
    unchecked: rclpy's check would cost a jumpctl call the import of rclpy, and a name that is
    no namespace has no daemon. Namespace characters are letters, digits, _ and /: `%` for `/`
    keeps every namespace's name its own."""
    folder = _private_folder()
    if folder is None:
        return None
    domain = os.environ.get("ROS_DOMAIN_ID") or "0"
    name = namespace.strip("/").replace("/", "%")
    return os.path.join(folder, f"{domain}{'%' if name else ''}{name}.sock")


def _same_user(conn: socket.socket) -> bool:
    """Whether the process at the other end of a Unix socket is this user's (SO_PEERCRED)."""
    pid, uid, gid = struct.unpack("3i", conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED,
                                                        struct.calcsize("3i")))
    return uid == os.getuid()


class DaemonSilent(RuntimeError):
    """A daemon's socket accepts, but the daemon does not greet: it is stopped or stuck. The
    request was not sent."""


def call(namespace: str, request: dict, on_feedback=None) -> Optional[dict]:
    """The daemon's answer to `request`, or None where no daemon of this user answers for this
    stack (no socket, a stale one, a path too long, a folder not private). DaemonSilent where
    one holds the socket but does not greet within HELLO_TIMEOUT (nothing was sent);
    RuntimeError where it goes silent for SILENCE_TIMEOUT after the request. A jump's feedback
    comes first, a {"feedback": state} line each, for on_feedback(state) if given (an
    OSError of its own would be reported as the daemon's; jumpctl's LiveLine raises none)."""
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
    with conn, conn.makefile("rb") as answer:
        conn.settimeout(HELLO_TIMEOUT)
        try:
            hello = _line(answer.readline())
        except OSError:
            hello = None
        if hello != HELLO:
            raise DaemonSilent(f"the stack's jumpctl daemon ({path}) did not answer within "
                               f"{HELLO_TIMEOUT:g} s (is its `jumpctl up` stopped?)")
        conn.settimeout(SILENCE_TIMEOUT)
        try:
            conn.sendall(json.dumps(request).encode() + b"\n")
            while True:
                news = _line(answer.readline())
                if isinstance(news, dict) and "feedback" in news:
                    if on_feedback is not None:
                        on_feedback(news["feedback"])
                elif news != ALIVE:
                    break
        except TimeoutError:
            raise RuntimeError(f"the stack's jumpctl daemon ({path}) went silent for "
                               f"{SILENCE_TIMEOUT:g} s during the call (is its `jumpctl up` "
                               "stopped?); what it was asked may still run on the stack") \
                from None
        except OSError as error:
            raise RuntimeError(f"the stack's jumpctl daemon ({path}): {error}") from None
    if not isinstance(news, dict):
        raise RuntimeError(f"the stack's jumpctl daemon ({path}) closed the connection "
                           "without an answer")
    return news


HELLO = {"hello": "jumpctl daemon"}  # a daemon's first line on every connection
ALIVE = {"alive": True}  # a daemon's line while a call runs without feedback


def _line(line: bytes):
    """A JSON line's value; None for a line cut short (the daemon gave up on writing it) or not
    JSON."""
    try:
        return json.loads(line) if line.endswith(b"\n") else None
    except ValueError:
        return None


class _Lines:
    """What goes back to one caller, a JSON line each, written by a thread of its own: a
    jump's feedback comes on the daemon client's executor thread, which must never wait on a
    caller's socket (results and verdicts of every call go through it), so feedback is queued
    (at most FEEDBACK_HELD lines; more are dropped) and the answer goes last."""

    def __init__(self, out) -> None:
        self._out = out
        self._queue: "queue.SimpleQueue[Optional[dict]]" = queue.SimpleQueue()
        self._lock = threading.Lock()  # feedback and the answer come on different threads
        self._held = 0
        self._answered = False
        self._writer = threading.Thread(target=self._write, name="jumpctl_daemon_lines",
                                        daemon=True)
        self._writer.start()

    def feedback(self, state: dict) -> None:
        with self._lock:
            if not self._answered and self._held < FEEDBACK_HELD:  # after the answer: late
                self._held += 1
                self._queue.put({"feedback": state})

    def last(self, answer: dict) -> None:
        """The answer, after the feedback queued before it; returns once it is written or the
        caller is given up on."""
        with self._lock:
            self._answered = True
            self._queue.put(answer)
            self._queue.put(None)
        self._writer.join()

    def _write(self) -> None:
        gone = False
        while True:
            try:
                news = self._queue.get(timeout=HEARTBEAT)
            except queue.Empty:
                news = ALIVE  # the caller knows the daemon runs
            if news is None:
                break
            if "feedback" in news:
                with self._lock:
                    self._held -= 1
            if gone:
                continue
            try:
                line = json.dumps(news).encode()
            except (TypeError, ValueError) as error:  # a bug: the caller hears of it
                line = json.dumps({"error": f"jumpctl daemon: not JSON: {error}"}).encode()
            try:
                self._out.write(line + b"\n")
            except OSError:  # the caller has gone (a Ctrl-C) or stopped reading: nobody to
                gone = True  # answer


class Daemon:
    """Serves `jumpctl jump` calls for the stack in `namespace` until close(), one at a time,
    with one StackClient made ready before the socket opens."""

    def __init__(self, namespace: str) -> None:
        from jump_stack_pkg.client import StackClient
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
                try:
                    if call(self._namespace, {"command": "ping"}) is not None:
                        return f"another daemon answers on {self.path}"
                except RuntimeError as error:  # one that holds it stopped: it is not ours
                    return str(error)
                os.unlink(self.path)  # left by a daemon that was killed
            daemon = self

            class Handler(socketserver.StreamRequestHandler):
                def handle(self) -> None:
                    if not _same_user(self.connection):
                        return
                    self.connection.settimeout(REQUEST_TIMEOUT)
                    try:
                        self.wfile.write(json.dumps(HELLO).encode() + b"\n")
                        request = json.loads(self.rfile.readline())
                    except (OSError, ValueError):
                        return
                    # A caller that stops reading (suspended, a slow pipe) holds up only its
                    # own writer: a write blocked WRITE_TIMEOUT gives up on it.
                    self.connection.settimeout(WRITE_TIMEOUT)
                    lines = _Lines(self.wfile)
                    answer = {"error": "jumpctl daemon: a request is a JSON object"}
                    try:
                        if isinstance(request, dict):
                            answer = daemon.answer(request, lines.feedback)
                    except Exception as error:  # noqa: BLE001 - the caller is told
                        answer = {"error": f"jumpctl daemon: {type(error).__name__}: {error}"}
                    finally:  # the writer ends, whatever answer() did
                        lines.last(answer)
                    if "down" in answer:  # answered first: then the launcher stops, as on
                        os.kill(os.getpid(), signal.SIGTERM)  # a SIGTERM from anyone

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
        from jump_sim_pkg.cli.calls import jump_args_of, run_jump_call
        if request.get("command") == "ping":
            return {"pong": True}
        if request.get("command") == "down":  # `jumpctl down`: this stack stops
            return {"down": {"pid": os.getpid()}}
        if request.get("command") != "jump":
            return {"error": f"jumpctl daemon: unknown command {request.get('command')!r}"}
        if not isinstance(request.get("args"), dict):
            return {"error": "jumpctl daemon: a jump request has its args as a JSON object"}
        try:
            args = jump_args_of(request["args"])
        except Refused as error:
            return {"refused": str(error)}
        with self._one_at_a_time:
            try:
                status, report = run_jump_call(self._client, args, on_state)
            except Refused as error:
                return {"refused": str(error)}
            except Exception as error:  # noqa: BLE001 - the caller gets it, the daemon serves on
                return {"error": str(error) if isinstance(error, RuntimeError)
                        else f"jumpctl daemon: {type(error).__name__}: {error}"}
        with contextlib.suppress(OSError):  # the launcher's stderr gone: the answer stands
            print(f"jumpctl daemon: jump of design {report['design']['design_id']}, exit "
                  f"{status}", file=sys.stderr, flush=True)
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
