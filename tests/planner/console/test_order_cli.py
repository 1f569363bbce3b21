"""`skillplan order add|list|cancel --server URL [--token T]` against a real console server:
what it prints, its exit codes, and its messages when the server is down or the token wrong;
and `skillplan serve` killed with SIGKILL with orders queued and running: after a restart
every order ends done or with a reason, none lost."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from conftest import free_port, serve
from planner.cli.app import main
from planner.console import Settings, create_app

FINAL = {"done", "failed", "cancelled"}


@pytest.fixture
def fleet_server(runs_root: Path) -> Iterator[str]:
    yield from serve(create_app(Settings(runs_root=runs_root, token="s3cret", pace=1.0)))


def order(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["order", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_add_list_cancel(fleet_server: str, capsys: pytest.CaptureFixture[str]) -> None:
    at = ["--server", fleet_server, "--token", "s3cret"]
    code, out, _ = order(capsys, "add", "box1 on press table", "--priority", "2", *at)
    assert code == 0 and out == "order o1 taken (queued)\n"
    code, out, _ = order(capsys, "list", *at)
    assert code == 0 and out.startswith("rotor_press fleet (symbolic), clock ")
    assert "   o1  " in out and "p2   box1 on press table" in out
    code, out, _ = order(capsys, "cancel", "o1", *at, "--json")
    assert code == 0 and json.loads(out)["state"] == "cancelled"
    code, _, err = order(capsys, "cancel", "o1", *at)
    assert code == 3 and "order o1 is already cancelled" in err
    code, _, err = order(capsys, "cancel", "o9", *at)
    assert code == 2 and "no order 'o9'; the orders are: o1" in err
    code, _, err = order(capsys, "add", "box1 on the moon", *at)
    assert code == 2 and "moon" in err


def test_a_wrong_or_missing_token_is_said(
    fleet_server: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("SKILLPLAN_TOKEN", raising=False)
    code, _, err = order(capsys, "list", "--server", fleet_server)
    assert code == 5 and "the server wants a token" in err
    code, _, err = order(capsys, "list", "--server", fleet_server, "--token", "nope")
    assert code == 5 and "refused the token given" in err
    monkeypatch.setenv("SKILLPLAN_TOKEN", "s3cret")
    assert order(capsys, "list", "--server", fleet_server)[0] == 0


def test_a_server_that_does_not_answer_is_said(capsys: pytest.CaptureFixture[str]) -> None:
    url = f"http://127.0.0.1:{free_port()}"
    code, _, err = order(capsys, "list", "--server", url)
    assert code == 4 and f"the server at {url} does not answer" in err
    assert "is `skillplan serve` running there?" in err
    code, _, err = order(capsys, "list", "--server", "127.0.0.1:8765")
    assert code == 2 and "give the console's URL, http://HOST:PORT" in err


def _serve(port: int, runs: Path) -> subprocess.Popen[bytes]:
    argv = [sys.executable, "-m", "planner.cli.app", "serve", "rotor_press", "--port", str(port)]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [*argv, "--runs", str(runs), "--pace", "20"], stderr=subprocess.DEVNULL, env=env
    )


def _get(url: str) -> Any:
    with urllib.request.urlopen(url, timeout=10) as r:
        return json.load(r)


def _until(what: str, check: Any, limit_s: float = 120) -> Any:
    deadline = time.monotonic() + limit_s
    while True:
        try:
            found = check()
        except OSError:
            found = None
        if found:
            return found
        assert time.monotonic() < deadline, f"never: {what}"
        time.sleep(0.2)


def test_kill_9_with_orders_in_hand_and_a_restart_loses_none(
    runs_root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    server = _serve(port, runs_root)
    try:
        _until("the server answers", lambda: _get(url + "/api/orders"))
        for goal in ("box1 on press table", "box2 on press table", "box3 on press table"):
            assert main(["order", "add", goal, "--server", url]) == 0
        capsys.readouterr()

        def in_flight() -> dict[str, str] | None:
            states = {o["id"]: o["state"] for o in _get(url + "/api/orders")["orders"]}
            return states if "running" in states.values() else None

        before = _until("an order running", in_flight)
        assert set(before.values()) - FINAL  # some still in hand when killed
        server.send_signal(signal.SIGKILL)
        server.wait(timeout=30)
        server = _serve(port, runs_root)  # the same runs folder: the fleet's is there

        def finished() -> dict[str, Any] | None:
            got = {o["id"]: o for o in _get(url + "/api/orders")["orders"]}
            return got if got and all(o["state"] in FINAL for o in got.values()) else None

        after = _until("every order finished after the restart", finished)
    finally:
        server.send_signal(signal.SIGKILL)
        server.wait(timeout=30)
    assert sorted(after) == ["o1", "o2", "o3"]  # none lost, none made twice
    for o in after.values():
        assert o["state"] == "done" or o["reason"], o
    assert [o["state"] for o in after.values()] == ["done", "done", "done"]


def test_ctrl_c_ends_serve_with_a_page_s_orders_stream_open(runs_root: Path) -> None:
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    server = _serve(port, runs_root)
    try:
        _until("the server answers", lambda: _get(url + "/api/orders"))
        stream = urllib.request.urlopen(url + "/api/orders/events", timeout=30)
        assert stream.readline().startswith(b": ")  # the stream is open, and stays so
        server.send_signal(signal.SIGINT)
        assert server.wait(timeout=30) == 0  # the open stream is cut; serve ends
        stream.close()
    finally:
        if server.poll() is None:
            server.kill()
            server.wait(timeout=30)
