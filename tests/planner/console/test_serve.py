"""`skillplan serve`: the bind and token rules (refused before anything listens), the server as
a user starts it, the scenario given on the command line."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from planner.cli.app import main
from planner.cli.serve import is_loopback
from planner.console import Settings, create_app
from planner.console.models import Backend, Planner
from planner.execution.backends import BACKENDS
from planner.planning import PLANNERS

ROTOR_PRESS = Path(__file__).resolve().parents[3] / "scenarios" / "bundled" / "rotor_press.toml"


@pytest.mark.parametrize("host", ["0.0.0.0", "192.0.2.7", "::", "example.org"])
def test_other_host_without_token_is_refused(host: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--host", host]) == 2
    err = capsys.readouterr().err
    assert f"--host {host}" in err and "--token" in err


@pytest.mark.parametrize(
    ("host", "loopback"),
    [
        ("127.0.0.1", True),
        ("::1", True),
        ("localhost", True),
        ("127.3.2.1", True),
        ("0.0.0.0", False),
    ],
)
def test_loopback_hosts(host: str, loopback: bool) -> None:
    assert is_loopback(host) is loopback


def test_bad_scenario_is_refused_before_serving(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "no_such_scenario", "--port", "1"]) == 2
    assert "unknown scenario 'no_such_scenario'" in capsys.readouterr().err


def test_bad_port_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--port", "70000"]) == 2
    assert "--port must be 1..65535" in capsys.readouterr().err


def test_api_choices_are_the_registries() -> None:
    assert set(Backend.__args__) == set(BACKENDS)  # type: ignore[attr-defined]
    assert set(Planner.__args__) == set(PLANNERS)  # type: ignore[attr-defined]


def test_serve_answers_on_the_loopback(tmp_path: Path, loopback_port: int) -> None:
    """`skillplan serve` as a user starts it: the page and the API answer, Ctrl-C ends it."""
    port = loopback_port
    argv = [sys.executable, "-m", "planner.cli.app", "serve", "rotor_press", "--port", str(port)]
    proc = subprocess.Popen([*argv, "--runs", str(tmp_path / "runs")], stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/scenarios") as r:
                    assert json.load(r)["default"] == "rotor_press"
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline, "serve did not start"
                time.sleep(0.2)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/") as r:
            assert b"skillplan console" in r.read()
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    assert f"http://127.0.0.1:{port}/" in err.decode()


def test_the_scenario_given_to_serve_comes_first(tmp_path: Path) -> None:
    path = tmp_path / "my_cell.toml"
    path.write_text(ROTOR_PRESS.read_text(encoding="utf-8"))
    client = TestClient(create_app(Settings(runs_root=tmp_path / "runs", scenario=str(path))))
    data = client.get("/api/scenarios").json()
    assert data["default"] == "my_cell"
    assert {"name": "my_cell", "origin": "file"}.items() <= data["scenarios"][-1].items()
