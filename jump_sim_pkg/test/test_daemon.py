"""Where jumpctl's daemon puts its socket: a folder of this user's alone, one name a namespace;
and how it writes to a caller."""

import json
import os
import socket
import socketserver
import threading

from jump_sim_pkg.cli import daemon


def test_each_namespace_has_a_socket_of_its_own(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    monkeypatch.setenv("ROS_DOMAIN_ID", "7")
    names = [daemon.socket_path(ns) for ns in ("/", "/root", "/a/b", "/a_b", "/a")]
    assert len(set(names)) == len(names), names
    # a namespace as jumpctl is given it, and as full_namespace writes it: one socket
    assert daemon.socket_path("") == daemon.socket_path("/")
    assert daemon.socket_path("a/b") == daemon.socket_path("/a/b/") == daemon.socket_path("/a/b")
    assert all(os.path.dirname(name) == str(tmp_path / "jump-stack") for name in names)
    assert oct((tmp_path / "jump-stack").stat().st_mode & 0o777) == "0o700"


def test_no_socket_and_no_call_where_the_folder_is_not_private(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    (tmp_path / "jump-stack").mkdir(mode=0o755)
    os.chmod(tmp_path / "jump-stack", 0o755)  # others may enter: another user could answer
    assert daemon.socket_path("/") is None
    assert daemon.call("/", {"command": "ping"}) is None  # jumpctl discovers the stack itself


def test_no_daemon_answers_where_no_socket_is():
    assert daemon.call("/nobody_serves_this_namespace", {"command": "ping"}) is None


def test_a_request_the_daemon_cannot_read_gets_an_error_not_a_crash():
    # answer() before any stack is involved: the checks come first
    serving = daemon.Daemon.__new__(daemon.Daemon)  # no client: these answers need none
    assert serving.answer({"command": "ping"}) == {"pong": True}
    assert "unknown command" in serving.answer({"command": "fly"})["error"]
    assert "args" in serving.answer({"command": "jump", "args": [1, 2]})["error"]


def _read_lines(sock) -> list:
    with sock.makefile("rb") as lines:
        return [json.loads(line) for line in lines]


def _writer(sock):
    """What the daemon's handler writes to, as socketserver gives it (sendall)."""
    return socketserver._SocketWriter(sock)


def _in_thread(target, *args) -> threading.Thread:
    """target(*args) on a daemon thread: a test whose code hangs fails, and does not wait."""
    thread = threading.Thread(target=target, args=args, daemon=True)
    thread.start()
    return thread


def test_a_caller_gets_its_feedback_in_order_then_the_answer():
    ours, theirs = socket.socketpair()
    read = []
    reader = _in_thread(lambda: read.extend(_read_lines(theirs)))
    lines = daemon._Lines(_writer(ours))
    for phase in range(5):
        lines.feedback({"phase": phase})
    answered = _in_thread(lines.last, {"exit": 0})
    answered.join(10.0)
    assert not answered.is_alive()  # the writer ended with the answer
    ours.close()
    reader.join(10.0)
    theirs.close()
    assert [line for line in read if line != daemon.ALIVE] == (
        [{"feedback": {"phase": p}} for p in range(5)] + [{"exit": 0}])


def test_a_call_without_news_says_it_is_alive_every_heartbeat():
    # what lets a caller tell a long quiet call (a queued jump) from a stopped daemon
    ours, theirs = socket.socketpair()
    lines = daemon._Lines(_writer(ours))
    theirs.settimeout(10 * daemon.HEARTBEAT)
    with theirs.makefile("rb") as heard:
        assert json.loads(heard.readline()) == daemon.ALIVE
        assert json.loads(heard.readline()) == daemon.ALIVE
        answered = _in_thread(lines.last, {"exit": 0})
        while (line := json.loads(heard.readline())) == daemon.ALIVE:
            pass
        assert line == {"exit": 0}
    answered.join(10.0)
    ours.close()
    theirs.close()


def test_a_caller_that_stops_reading_never_holds_up_the_feedback_s_thread():
    # the feedback comes on the daemon client's executor thread, which every call's results
    # and verdicts go through: a caller whose socket is full (suspended, say) must not stop it
    ours, theirs = socket.socketpair()
    ours.settimeout(0.5)  # the handler's WRITE_TIMEOUT, shortened
    lines = daemon._Lines(_writer(ours))
    big = "x" * 100_000  # a few of these fill the socket's buffer
    fed = _in_thread(lambda: [lines.feedback({"pad": big}) for _ in range(1000)])
    fed.join(10.0)
    assert not fed.is_alive()  # each call queued (or dropped) its line, none waited
    answered = _in_thread(lines.last, {"exit": 0})
    answered.join(10.0)
    assert not answered.is_alive()  # the blocked write gave up: the caller is given up on
    ours.close()
    theirs.settimeout(5.0)
    said = b""
    while chunk := theirs.recv(1 << 20):
        said += chunk
    theirs.close()
    # whole feedback lines from the start, at most FEEDBACK_HELD of them, and no answer
    whole = [line for line in said.split(b"\n")[:-1] if json.loads(line) != daemon.ALIVE]
    assert 0 < len(whole) <= daemon.FEEDBACK_HELD
    assert all(json.loads(line) == {"feedback": {"pad": big}} for line in whole)


def test_an_answer_cut_short_is_a_daemon_that_closed_without_one(tmp_path, monkeypatch):
    # what a caller reads after its daemon gave up on writing to it: feedback, then a line
    # with no end
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    path = daemon.socket_path("/cut")
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(path)
    server.listen(1)

    def serve() -> None:
        conn, _ = server.accept()
        with conn:
            conn.sendall(json.dumps(daemon.HELLO).encode() + b"\n")
            conn.makefile("rb").readline()  # the request
            conn.sendall(b'{"feedback": {"phase": 1}}\n{"exit": 0, "rep')

    serving = _in_thread(serve)
    heard = []
    try:
        daemon.call("/cut", {"command": "ping"}, on_feedback=heard.append)
    except RuntimeError as error:
        assert "closed the connection without an answer" in str(error)
    else:
        raise AssertionError("a cut answer was taken")
    finally:
        serving.join(5.0)
        server.close()
    assert heard == [{"phase": 1}]
