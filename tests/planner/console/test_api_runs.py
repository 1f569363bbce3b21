"""A run's state as the API serves it while it runs and after: steps as they commit, the real
makespan of a stopped run, a run continued from the CLI, one run per floor, the robot poses
streamed during a drive; and the edges of the API: a chunked body over the limit, the OpenAPI
schema behind the token, 404s that say nothing of the server's folders, goals with a name the
reading chose for the user."""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from test_api import GOAL, Gate, events, run_to_end

from planner.cli.app import main
from planner.console import Settings, create_app, runs
from planner.execution.session import resume_run


def held_at(runs_root: Path, step: int) -> tuple[TestClient, Gate, str]:
    """A client whose first run is held before plan step ``step``."""
    gate = Gate(at=step)
    client = TestClient(create_app(Settings(runs_root=runs_root), step_gate=gate))
    run_id = client.post("/api/runs", json=GOAL).json()["id"]
    assert gate.reached.wait(30)
    return client, gate, run_id


def test_a_running_run_shows_its_steps_as_they_commit(runs_root: Path) -> None:
    client, gate, run_id = held_at(runs_root, 3)
    state = client.get(f"/api/runs/{run_id}").json()
    gate.release.set()
    assert state["state"] == "running"
    assert [s["skill"] for s in state["steps"]] == ["drive_to_station", "pick"]
    assert [s["index"] for s in state["steps"]] == [1, 2]


def test_a_stopped_run_reports_the_makespan_of_its_steps(runs_root: Path) -> None:
    client, gate, run_id = held_at(runs_root, 3)
    client.post(f"/api/runs/{run_id}/stop")
    gate.release.set()
    events(client, run_id)
    state = client.get(f"/api/runs/{run_id}").json()
    steps = state["steps"]
    assert state["status"] == "stopped" and len(steps) == 2
    assert state["makespan_s"] == pytest.approx(steps[-1]["end_s"] - steps[0]["start_s"], abs=1e-3)
    assert state["makespan_s"] > 0


def test_a_run_resumed_from_the_cli_shows_its_real_state(runs_root: Path) -> None:
    client, gate, run_id = held_at(runs_root, 3)
    client.post(f"/api/runs/{run_id}/stop")
    gate.release.set()
    events(client, run_id)
    seen: list[dict[str, Any]] = []

    def look(k: int, n: int, call: object, elapsed: float) -> None:
        seen.append(client.get(f"/api/runs/{run_id}").json())

    resume_run(runs_root / run_id, progress=look)  # what `skillplan run --resume` calls
    assert seen[0]["state"] == "running" and seen[0]["status"] is None
    assert "skillplan run --resume" in seen[0]["message"]
    assert client.get(f"/api/runs/{run_id}").json()["status"] == "succeeded"
    listed = client.get("/api/runs").json()["runs"]
    assert [r["status"] for r in listed if r["id"] == run_id] == ["succeeded"]


def test_resume_through_the_cli_main_too(
    runs_root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    client, gate, run_id = held_at(runs_root, 2)
    client.post(f"/api/runs/{run_id}/stop")
    gate.release.set()
    events(client, run_id)
    assert main(["run", "--resume", str(runs_root / run_id), "--json"]) == 0
    capsys.readouterr()
    state = client.get(f"/api/runs/{run_id}").json()
    assert state["state"] == "done" and state["status"] == "succeeded"


def test_a_run_of_another_robot_on_a_busy_floor_is_409_with_the_reason(runs_root: Path) -> None:
    client, gate, run_id = held_at(runs_root, 2)
    other = client.post("/api/runs", json={**GOAL, "robot": "pr2"})  # the PR2 in its place
    gate.release.set()
    assert other.status_code == 409
    detail = other.json()["detail"]
    assert f"rotor_press is busy with run {run_id}" in detail
    assert "floor to itself" in detail and "POST /api/orders" in detail
    assert len(client.get("/api/runs").json()["runs"]) == 1  # nothing was started


def test_a_chunked_body_over_the_limit_is_413(runs_root: Path) -> None:
    small = TestClient(create_app(Settings(runs_root=runs_root, max_upload_bytes=2048)))

    def chunks() -> Iterator[bytes]:
        yield b'{"filename": "big.toml", "toml": "'
        for _ in range(10):
            yield b"#" * 500
        yield b'"}'

    r = small.post("/api/scenarios", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and "limit of 2048 bytes" in r.json()["detail"]


def test_the_openapi_schema_needs_the_token(runs_root: Path) -> None:
    client = TestClient(create_app(Settings(runs_root=runs_root, token="s3cret")))
    assert client.get("/api/openapi.json").status_code == 401
    right = client.get("/api/openapi.json", headers={"Authorization": "Bearer s3cret"})
    assert right.status_code == 200 and "/api/runs" in right.json()["paths"]


def test_a_404_does_not_show_the_servers_folders(client: TestClient, runs_root: Path) -> None:
    run_to_end(client)
    for path in ("/api/runs/nope", "/api/runs/nope/trace", "/api/runs/nope/keyframes/0"):
        r = client.get(path)
        assert r.status_code == 404 and str(runs_root) not in r.text, path
        assert "GET /api/runs lists them" in r.json()["detail"]


def test_a_name_the_reading_chose_blocks_the_goal(client: TestClient) -> None:
    picked = client.post("/api/goal/explain", json={**GOAL, "goal": "box1 on press"}).json()
    assert picked["ok"]  # it reads, as the table...
    press = picked["clauses"][0]["names"][1]
    assert press["phrase"] == "press" and press["unresolved"]
    assert picked["blocking"] == [
        "'press' could be rotor_press_station or rotor_press_table: say which (e.g. "
        "'rotor_press_table')"
    ]  # ...but the station was meant as much: the console asks
    chosen = client.post("/api/goal/explain", json={**GOAL, "goal": "box on press table"}).json()
    assert chosen["blocking"] == []  # 'box' is any of box1, box2: every candidate kept


@pytest.mark.sim
def test_a_sim_drive_streams_the_robot_moving(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the sim runs flat out (the drive in well under a second here) and the poses are read on the
    # wall clock: read them at 20 Hz, not 4, so that the drive has samples on a loaded machine
    monkeypatch.setattr(runs, "POSE_S", 0.05)
    _, stream = run_to_end(client, goal="go to warehouse", backend="sim")
    assert stream[-1][1]["status"] == "succeeded"
    kinds = [k for k, _ in stream]
    start, end = kinds.index("progress"), kinds.index("world", kinds.index("progress"))
    during = [d for k, d in stream[start:end] if k == "poses"]
    # the drive is mostly along y (3.0 -> 1.0 m): positions, not x alone, tell the samples apart
    xys = [tuple(d["robots"]["little_helper"][:2]) for d in during]
    assert len(xys) >= 3 and len(set(xys)) >= 3  # moving, not a jump at the step's end
    assert all(b["t"] > a["t"] for a, b in itertools.pairwise(during))
    last_world = [d for k, d in stream if k == "world"][-1]
    robot = last_world["robots"][0]
    assert json.dumps(robot["station"]) == '"warehouse"'
