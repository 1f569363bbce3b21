"""`skillplan serve`: the bind and token rules, refused before anything listens."""

from __future__ import annotations

import pytest

from planner.cli.app import main
from planner.cli.serve import is_loopback
from planner.console.models import Backend, Planner
from planner.execution.backends import BACKENDS
from planner.planning import PLANNERS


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
