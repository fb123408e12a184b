"""Where jumpctl's daemon puts its socket: a folder of this user's alone, one name a namespace."""

import os

from jump_sim_pkg import daemon


def test_each_namespace_has_a_socket_of_its_own(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    monkeypatch.setenv("ROS_DOMAIN_ID", "7")
    names = [daemon.socket_path(ns) for ns in ("/", "/root", "/a/b", "/a_b", "/a")]
    assert len(set(names)) == len(names), names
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
