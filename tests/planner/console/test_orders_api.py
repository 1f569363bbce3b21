"""/api/orders under FastAPI's test client: orders for the server's fleet (rotor_press,
symbolic, the clock flat out), their states and events, refusals with the reason, cancel, the
fleet's schedule, and the floor shared with single runs (409 either way)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from test_api import GOAL, Gate

from planner.console import Settings, create_app

FINAL = {"done", "failed", "cancelled"}
PACE = 4.0  # the sim fleet's simulated s per wall s at most


@pytest.fixture
def orders(runs_root: Path) -> TestClient:
    return TestClient(create_app(Settings(runs_root=runs_root, pace=None)))


def until_final(client: TestClient, ids: list[str], limit_s: float = 60) -> dict[str, Any]:
    """The orders once every one of ``ids`` is finished (a test of a hang fails, not waits)."""
    deadline = time.monotonic() + limit_s
    while True:
        got = {o["id"]: o for o in client.get("/api/orders").json()["orders"]}
        if all(got[i]["state"] in FINAL for i in ids):
            return got
        assert time.monotonic() < deadline, f"orders not finished: {got}"
        time.sleep(0.1)


def test_orders_are_taken_planned_and_done(orders: TestClient, runs_root: Path) -> None:
    before = orders.get("/api/fleet").json()
    assert before["open"] is False and before["scenario"] == "rotor_press"
    a = orders.post("/api/orders", json={"goal": "box1 on press table"})
    b = orders.post("/api/orders", json={"goal": "box2 on press table", "priority": 2})
    assert a.status_code == b.status_code == 201
    assert (a.json()["id"], b.json()["id"]) == ("o1", "o2") and a.json()["state"] == "queued"
    got = until_final(orders, ["o1", "o2"])
    assert got["o1"]["state"] == got["o2"]["state"] == "done"
    assert got["o2"]["finished_s"] < got["o1"]["finished_s"]  # priority 2 first
    assert orders.get("/api/orders/o1").json() == got["o1"]
    fleet = orders.get("/api/fleet").json()
    assert fleet["open"] and {s["state"] for s in fleet["steps"]} == {"done"}
    assert {tuple(s["orders"]) for s in fleet["steps"]} == {("o1",), ("o2",)}
    box = next(o for o in fleet["world"]["objects"] if o["id"] == "box2")
    assert box["where"].startswith("on rotor_press_table")
    assert (runs_root / "fleet-rotor_press" / "world.sqlite").is_file()
    assert orders.get("/api/runs").json()["runs"] == []  # the fleet's folder is not a run


def test_an_order_s_life_is_on_the_event_stream(orders: TestClient) -> None:
    orders.post("/api/orders", json={"goal": "box1 on press table"})
    until_final(orders, ["o1"])
    seen = []
    with orders.stream("GET", "/api/orders/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("data: ") and '"order"' in line:
                seen.append(json.loads(line[6:]))
                if seen[-1]["state"] == "done":
                    break
    assert [e["state"] for e in seen] == ["queued", "planned", "running", "done"]
    assert [e["index"] for e in seen] == [0, 1, 2, 3] and {e["order"] for e in seen} == {"o1"}


@pytest.mark.parametrize(
    ("body", "words"),
    [
        ({"goal": "frobnicate"}, "cannot read 'frobnicate'"),
        ({"goal": "box9 on press table"}, "box9"),
        ({"goal": "box1 on press table", "robot": "r2d2"}, "r2d2"),
        ({"goal": "box1 on press table", "deadline_s": -1}, "deadline_s"),
        ({"goal": "box1 on press table", "priority": 1000}, "priority"),
    ],
)
def test_a_bad_order_is_422_with_the_reason(
    orders: TestClient, body: dict[str, Any], words: str
) -> None:
    r = orders.post("/api/orders", json=body)
    assert r.status_code == 422 and words in r.json()["detail"]


def test_an_order_that_contradicts_one_in_hand_is_refused(runs_root: Path) -> None:
    slow = TestClient(create_app(Settings(runs_root=runs_root, pace=1.0)))  # real time
    assert slow.post("/api/orders", json={"goal": "box1 on press table"}).status_code == 201
    r = slow.post("/api/orders", json={"goal": "box1 on the platform"})
    assert r.status_code == 422
    assert "contradicts order o1 ('box1 on press table') in hand" in r.json()["detail"]
    cancelled = slow.delete("/api/orders/o1")
    assert cancelled.status_code == 200 and cancelled.json()["state"] == "cancelled"
    again = slow.delete("/api/orders/o1")
    assert again.status_code == 409 and "already cancelled" in again.json()["detail"]


def test_an_unknown_order_is_404_naming_the_known_ones(orders: TestClient) -> None:
    assert "none yet" in orders.get("/api/orders/o1").json()["detail"]
    orders.post("/api/orders", json={"goal": "box1 on press table"})
    for r in (orders.get("/api/orders/o7"), orders.delete("/api/orders/o7")):
        assert r.status_code == 404 and "the orders are: o1" in r.json()["detail"]


def test_the_floor_is_the_fleet_s_or_a_run_s(runs_root: Path) -> None:
    gate = Gate(at=2)
    client = TestClient(create_app(Settings(runs_root=runs_root, pace=1.0), step_gate=gate))
    run_id = client.post("/api/runs", json=GOAL).json()["id"]
    assert gate.reached.wait(30)
    r = client.post("/api/orders", json={"goal": "box2 on press table"})
    assert (
        r.status_code == 409 and f"run {run_id} has the floor of rotor_press" in r.json()["detail"]
    )
    client.post(f"/api/runs/{run_id}/stop")
    gate.release.set()
    deadline = time.monotonic() + 30
    while client.get(f"/api/runs/{run_id}").json()["state"] != "done":
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert client.post("/api/orders", json={"goal": "box2 on press table"}).status_code == 201
    r = client.post("/api/runs", json={**GOAL, "goal": "box3 on press table"})
    assert (
        r.status_code == 409 and "the fleet works on rotor_press (orders o1" in r.json()["detail"]
    )


@pytest.mark.sim
def test_a_sim_fleet_streams_its_robots_driving(runs_root: Path) -> None:
    # paced (simulated s per wall s at most, kept within a step): flat out, the drive can end
    # between two looks of the stream (every POLL_S of wall time)
    client = TestClient(create_app(Settings(runs_root=runs_root, pace=PACE, fleet_backend="sim")))
    assert client.post("/api/orders", json={"goal": "go to warehouse"}).status_code == 201
    seen: list[tuple[str, dict[str, Any]]] = []
    kind = ""
    with client.stream("GET", "/api/orders/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("event: "):
                kind = line[7:]
            elif line.startswith("data: "):
                seen.append((kind, json.loads(line[6:])))
                if kind == "order" and seen[-1][1]["state"] in FINAL:
                    break
    assert seen[-1][1]["state"] == "done"
    xy = [tuple(d["robots"]["little_helper"][:2]) for k, d in seen if k == "poses"]
    assert len(set(xy)) >= 3  # on its way, not only where it started and ended
