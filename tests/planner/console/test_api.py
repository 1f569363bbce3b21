"""The console's JSON API under FastAPI's test client: every endpoint, the same JSON as the
CLI's --json, auth, bad uploads, busy robots, a stop mid-run, 4xx messages (never a 500)."""

from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from domain.store.world_store import WorldStore
from planner.cli.app import main
from planner.console import Settings, create_app

ROTOR_PRESS = Path(__file__).resolve().parents[3] / "scenarios" / "bundled" / "rotor_press.toml"
GOAL = {"scenario": "rotor_press", "goal": "box1 on press table"}
BAD_TOML = '[scenario]\nname = "broken"\n\n[[stations]]\nid = "a"\nlabel = "a"\npose = [1.0]\n'


def events(client: TestClient, run_id: str) -> list[tuple[str, dict[str, Any]]]:
    """The run's event stream, read to its end: (event name, data)."""
    out, kind = [], ""
    with client.stream("GET", f"/api/runs/{run_id}/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("event: "):
                kind = line[7:]
            elif line.startswith("data: "):
                out.append((kind, json.loads(line[6:])))
    return out


def run_to_end(client: TestClient, **fields: Any) -> tuple[str, list[tuple[str, dict[str, Any]]]]:
    r = client.post("/api/runs", json={**GOAL, "backend": "symbolic", **fields})
    assert r.status_code == 202, r.text
    run_id = r.json()["id"]
    return run_id, events(client, run_id)


class Gate:
    """Holds a run before step ``at`` until released (the test then acts mid-run)."""

    def __init__(self, at: int) -> None:
        self.at, self.reached, self.release = at, threading.Event(), threading.Event()

    def __call__(self, run_id: str, k: int) -> None:
        if k == self.at:
            self.reached.set()
            assert self.release.wait(30), "the test never released the run"


def test_scenarios_lists_the_bundled_ones_with_rotor_press_first(client: TestClient) -> None:
    data = client.get("/api/scenarios").json()
    assert data["default"] == "rotor_press"
    assert {"rotor_press", "pr2_tabletop", "factory_small"} <= {
        s["name"] for s in data["scenarios"]
    }


def test_scenario_world_is_the_map_of_the_world_model(client: TestClient) -> None:
    w = client.get("/api/scenarios/rotor_press/world").json()
    assert w["floor"] == [8.0, 6.0]
    assert {s["id"] for s in w["stations"]} == {"warehouse", "rotor_press_station"}
    table = next(s for s in w["surfaces"] if s["id"] == "warehouse_table")
    assert table["corners"][0] == [2.05, 1.6]  # the corner frame's origin, world x, y [m]
    box1 = next(o for o in w["objects"] if o["id"] == "box1")
    assert box1["state"] == "on" and box1["where"].startswith("on warehouse_table")
    assert [r["id"] for r in w["robots"]] == ["little_helper"]


def test_unknown_scenario_is_404_with_the_known_names(client: TestClient) -> None:
    r = client.get("/api/scenarios/nope/world")
    assert r.status_code == 404
    assert "rotor_press" in r.json()["detail"]


def test_upload_is_validated_and_then_offered(client: TestClient, tmp_path: Path) -> None:
    text = ROTOR_PRESS.read_text(encoding="utf-8")
    r = client.post("/api/scenarios", json={"filename": "my cell.toml", "toml": text})
    assert r.status_code == 201, r.text
    name = r.json()["name"]
    assert name == "my_cell" and r.json()["origin"] == "upload"
    assert name in [s["name"] for s in client.get("/api/scenarios").json()["scenarios"]]
    plan = client.post("/api/plan", json={**GOAL, "scenario": name}).json()
    assert plan["status"] == "solved"
    again = client.post("/api/scenarios", json={"filename": "../../my cell.toml", "toml": text})
    assert again.json()["name"] == "my_cell-2"  # the server names the file; no path is taken
    assert not (tmp_path.parent / "my cell.toml").exists()


def test_malformed_upload_is_422_naming_the_file_and_key(client: TestClient) -> None:
    r = client.post("/api/scenarios", json={"filename": "broken.toml", "toml": BAD_TOML})
    assert r.status_code == 422
    detail = r.json()["detail"]
    assert detail.startswith("broken.toml") and "pose" in detail
    names = [s["name"] for s in client.get("/api/scenarios").json()["scenarios"]]
    assert "broken" not in names


def test_upload_that_is_not_toml_is_422(client: TestClient) -> None:
    r = client.post("/api/scenarios", json={"filename": "x.toml", "toml": "[[[ not toml"})
    assert r.status_code == 422 and "not valid TOML" in r.json()["detail"]


def test_upload_over_the_size_limit_is_413(runs_root: Path) -> None:
    small = TestClient(create_app(Settings(runs_root=runs_root, max_upload_bytes=2048)))
    r = small.post("/api/scenarios", json={"filename": "big.toml", "toml": "#" * 5000})
    assert r.status_code == 413 and "limit of 2048 bytes" in r.json()["detail"]


def test_goal_explain_shows_each_clause_its_names_and_unknown_words(client: TestClient) -> None:
    body = {"scenario": "rotor_press", "goal": "box on press table and go to the wearhouse"}
    ex = client.post("/api/goal/explain", json=body).json()
    first, second = ex["clauses"]
    assert not ex["ok"]
    assert first["ok"] and first["meaning"].endswith("any of box1, box2 on rotor_press_table")
    assert first["names"][0] == {
        "phrase": "box",
        "tier": "exact",
        "ids": ["box1", "box2"],
        "ambiguous": True,
        "unresolved": False,  # any of them: the goal keeps every candidate
    }
    assert not second["ok"] and "wearhouse" in second["error"]
    assert second["unknown"] == ["wearhouse"]


def test_plan_is_the_cli_plan_json(client: TestClient, capsys: pytest.CaptureFixture[str]) -> None:
    served = client.post("/api/plan", json=GOAL).json()
    assert main(["plan", "rotor_press", "--goal", GOAL["goal"], "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    served.pop("time_s"), printed.pop("time_s")
    assert served == printed


def test_unsolvable_goal_is_a_plan_status_not_an_error(client: TestClient) -> None:
    body = {"scenario": "factory_small", "goal": "box1 on platform", "robot": "pr2"}  # no platform
    r = client.post("/api/plan", json=body)
    assert r.status_code == 200
    assert r.json()["status"] == "unsolvable"
    assert "cannot be met (reach)" in r.json()["message"]  # the clause and its cause


@pytest.mark.parametrize(
    ("body", "status", "words"),
    [
        ({"scenario": "rotor_press", "goal": "the box on press table"}, 422, "ambiguous"),
        ({"scenario": "nope", "goal": "box on table"}, 404, "unknown scenario"),
        ({"scenario": "rotor_press"}, 422, "goal: Field required"),
        ({"scenario": "rotor_press", "goal": "x" * 3000}, 422, "at most 2000 characters"),
        ({**GOAL, "planner": "magic"}, 422, "planner"),
        ({**GOAL, "robot": "r2d2"}, 422, "neither a robot of this scenario"),
        (
            {"scenario": "rotor_press", "goal": "box1 on press table, holding box1"},
            422,
            "contradictory",
        ),
    ],
)
def test_bad_plan_requests_are_4xx_with_a_message(
    client: TestClient, body: dict[str, Any], status: int, words: str
) -> None:
    r = client.post("/api/plan", json=body)
    assert r.status_code == status
    assert words in r.json()["detail"]


def test_pddl_is_the_exported_domain_and_problem(client: TestClient, tmp_path: Path) -> None:
    served = client.post("/api/pddl", json=GOAL).json()
    assert main(["export-pddl", "rotor_press", "--goal", GOAL["goal"], "--out", str(tmp_path)]) == 0
    assert served["domain"] == (tmp_path / "domain.pddl").read_text(encoding="utf-8")
    assert served["problem"] == (tmp_path / "problem.pddl").read_text(encoding="utf-8")


def test_symbolic_run_succeeds_and_streams_its_trace(client: TestClient, runs_root: Path) -> None:
    run_id, stream = run_to_end(client)
    kinds = [k for k, _ in stream]
    assert kinds[0] == "state" and stream[-1] == ("state", {"state": "done", "status": "succeeded"})
    traced = [d["event"] for k, d in stream if k == "trace"]
    assert traced == ["plan"] + ["step_start", "step", "step_end"] * 6 + ["end"]
    assert kinds.count("progress") == 6 and kinds.count("world") == 8
    last_world = [d for k, d in stream if k == "world"][-1]
    box1 = next(o for o in last_world["objects"] if o["id"] == "box1")
    assert box1["where"].startswith("on rotor_press_table") and box1["last_seen"] is not None
    folder = runs_root / run_id
    on_disk = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    assert on_disk == [d for k, d in stream if k == "trace"]
    state = client.get(f"/api/runs/{run_id}").json()
    result = json.loads((folder / "result.json").read_text())
    assert state["state"] == "done" and state["status"] == "succeeded"
    assert {k: state[k] for k in result} == result  # the run --json object, plus state


def test_run_json_has_the_keys_of_the_cli_run_json(
    client: TestClient, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    run_id, _ = run_to_end(client)
    argv = ["run", "rotor_press", "--goal", GOAL["goal"], "--backend", "symbolic"]
    assert main([*argv, "--json", "--run-dir", str(tmp_path / "cli")]) == 0
    printed = json.loads(capsys.readouterr().out)
    served = client.get(f"/api/runs/{run_id}").json()
    assert set(printed) <= set(served)
    timeless = [
        [{k: v for k, v in s.items() if k != "duration_s"} for s in r["steps"]]
        for r in (served, printed)
    ]
    assert timeless[0] == timeless[1]


def test_history_lists_runs_with_trace(client: TestClient, runs_root: Path) -> None:
    run_id, _ = run_to_end(client)
    later = TestClient(create_app(Settings(runs_root=runs_root)))  # a server started later
    runs = later.get("/api/runs").json()["runs"]
    assert runs[0]["id"] == run_id and runs[0]["status"] == "succeeded" and not runs[0]["live"]
    trace = later.get(f"/api/runs/{run_id}/trace").json()
    assert trace[0]["event"] == "plan" and trace[-1]["event"] == "end"
    assert events(later, run_id) == [("trace", record) for record in trace]  # replayed
    assert later.get(f"/api/runs/{run_id}").json()["goal_text"] == GOAL["goal"]


def test_run_folders_are_found_by_id_only(client: TestClient) -> None:
    run_id, _ = run_to_end(client)
    for bad in ("..", "..%2F..%2Fetc", "%2Fetc%2Fpasswd", "nope"):
        r = client.get(f"/api/runs/{bad}/trace")
        assert r.status_code == 404, bad
    assert client.get(f"/api/runs/{run_id}/keyframes/0").status_code == 404  # symbolic: none
    assert client.get(f"/api/runs/{run_id}/video").status_code == 404
    assert client.get(f"/api/runs/{run_id}/keyframes/-1").status_code == 404


def test_second_run_of_a_busy_robot_is_409_and_stop_ends_it(runs_root: Path) -> None:
    gate = Gate(at=1)
    client = TestClient(create_app(Settings(runs_root=runs_root), step_gate=gate))
    first = client.post("/api/runs", json=GOAL).json()["id"]
    assert gate.reached.wait(30)
    r = client.post("/api/runs", json=GOAL)
    assert r.status_code == 409 and "little_helper is busy" in r.json()["detail"]
    assert client.get(f"/api/runs/{first}").json()["state"] == "running"
    assert client.post(f"/api/runs/{first}/stop").status_code == 200
    gate.release.set()
    assert events(client, first)[-1][1]["status"] == "stopped"
    assert client.post("/api/runs", json=GOAL).status_code == 202  # free again


def test_stop_mid_run_finishes_the_step_and_keeps_the_store_consistent(
    runs_root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    gate = Gate(at=3)  # held before step 3: steps 1 and 2 are committed
    client = TestClient(create_app(Settings(runs_root=runs_root), step_gate=gate))
    run_id = client.post("/api/runs", json=GOAL).json()["id"]
    assert gate.reached.wait(30)
    stop = client.post(f"/api/runs/{run_id}/stop").json()
    assert stop["message"] == "stopping after the current step"
    gate.release.set()
    stream = events(client, run_id)
    traced = [d for k, d in stream if k == "trace"]
    steps = ["step_start", "step", "step_end"] * 2
    assert [d["event"] for d in traced] == ["plan", *steps, "end"]
    assert traced[-1]["status"] == "stopped"
    state = client.get(f"/api/runs/{run_id}").json()
    assert state["status"] == "stopped" and len(state["steps"]) == 2
    assert state["unmet"] == ["on(box1, rotor_press_table)"]
    folder = runs_root / run_id
    with WorldStore.open(folder / "world.sqlite") as store:
        assert store.last_step() == 2
        assert store.world().held_by("little_helper").id == "box1"  # step 2 picked it
    # the stopped run continues from its last committed step to the goal
    assert main(["run", "--resume", str(folder), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "succeeded"


def test_stop_of_an_unknown_run_is_404(client: TestClient) -> None:
    assert client.post("/api/runs/nope/stop").status_code == 404


def test_bad_run_requests_are_4xx(client: TestClient) -> None:
    r = client.post("/api/runs", json={**GOAL, "faults": "gremlins@2"})
    assert r.status_code == 422 and "unknown fault 'gremlins'" in r.json()["detail"]
    r = client.post("/api/runs", json={**GOAL, "backend": "real"})
    assert r.status_code == 422 and "backend" in r.json()["detail"]
    r = client.post("/api/runs", json={**GOAL, "goal": "frobnicate"})
    assert r.status_code == 422 and "cannot read 'frobnicate'" in r.json()["detail"]


def test_faults_and_replans_reach_the_event_stream(client: TestClient) -> None:
    _, stream = run_to_end(client, faults="grasp_slip@2", seed=1)
    traced = [d["event"] for k, d in stream if k == "trace"]
    assert "fault" in traced and "replan" in traced
    assert stream[-1][1]["status"] == "succeeded"


API_CALLS = [
    ("get", "/api/scenarios", None),
    ("post", "/api/scenarios", {"filename": "a.toml", "toml": ""}),
    ("get", "/api/scenarios/rotor_press/world", None),
    ("post", "/api/goal/explain", GOAL),
    ("post", "/api/plan", GOAL),
    ("post", "/api/pddl", GOAL),
    ("post", "/api/runs", GOAL),
    ("get", "/api/runs", None),
    ("get", "/api/runs/x", None),
    ("get", "/api/runs/x/events", None),
    ("get", "/api/runs/x/trace", None),
    ("get", "/api/runs/x/world", None),
    ("get", "/api/runs/x/keyframes/0", None),
    ("get", "/api/runs/x/video", None),
    ("post", "/api/runs/x/stop", None),
    ("post", "/api/orders", {"goal": "box1 on press table"}),
    ("get", "/api/orders", None),
    ("get", "/api/orders/events?follow=false", None),
    ("get", "/api/orders/x", None),
    ("delete", "/api/orders/x", None),
    ("get", "/api/fleet", None),
]


def test_every_api_route_is_in_the_auth_list(client: TestClient) -> None:
    paths = client.get("/api/openapi.json").json()["paths"]
    routes = {(m, p) for p, ops in paths.items() for m in ops}
    listed = {
        (m, p.split("?")[0].replace("/x", "/{order_id}" if "orders" in p else "/{run_id}"))
        for m, p, _ in API_CALLS
    }
    listed = {(m, p.replace("/0", "/{index}")) for m, p in listed}
    listed = {(m, p.replace("rotor_press", "{name}")) for m, p in listed}
    assert routes == listed


@pytest.mark.parametrize(("method", "path", "body"), API_CALLS)
def test_with_a_token_every_api_call_needs_it(
    runs_root: Path, method: str, path: str, body: dict[str, Any] | None
) -> None:
    client = TestClient(create_app(Settings(runs_root=runs_root, token="s3cret")))
    call = getattr(client, method)
    kwargs = {"json": body} if body is not None else {}
    assert call(path, **kwargs).status_code == 401
    wrong = call(path, headers={"Authorization": "Bearer nope"}, **kwargs)
    assert wrong.status_code == 401 and "token" in wrong.json()["detail"]
    right = call(path, headers={"Authorization": "Bearer s3cret"}, **kwargs)
    assert right.status_code != 401


def test_the_page_and_its_files_need_no_token(runs_root: Path) -> None:
    client = TestClient(create_app(Settings(runs_root=runs_root, token="s3cret")))
    page = client.get("/")
    assert page.status_code == 200 and "skillplan console" in page.text
    assert client.get("/static/console.js").status_code == 200


def test_the_page_loads_nothing_from_elsewhere(client: TestClient) -> None:
    for path in ("/", "/static/console.js", "/static/console.css"):
        text = client.get(path).text
        assert "http://" not in text.replace("http://www.w3.org/2000/svg", "")
        assert "https://" not in text and "//cdn" not in text


def test_openapi_is_generated_from_the_models(client: TestClient) -> None:
    spec = client.get("/api/openapi.json").json()
    assert {"/api/plan", "/api/runs", "/api/runs/{run_id}", "/api/runs/{run_id}/stop"} <= set(
        spec["paths"]
    )
    schemas = spec["components"]["schemas"]
    assert set(schemas["RunRequest"]["properties"]) >= {
        "scenario",
        "goal",
        "backend",
        "faults",
        "seed",
    }
    assert "state" in schemas["RunState"]["properties"]


@pytest.mark.sim
def test_sim_run_streams_its_camera_keyframes(client: TestClient) -> None:
    """The sim backend built and run in the worker thread: keyframes as they are written."""
    run_id, stream = run_to_end(client, goal="go to warehouse", backend="sim")
    assert stream[-1][1]["status"] == "succeeded"
    frames = [d for k, d in stream if k == "keyframe"]
    assert frames == [{"index": 0, "name": "01_little_helper_drive_to_station.png"}]
    png = client.get(f"/api/runs/{run_id}/keyframes/0")
    assert png.headers["content-type"] == "image/png" and png.content.startswith(b"\x89PNG")
    assert client.get(f"/api/runs/{run_id}").json()["keyframes"] == 1
