"""/api/plan makes the check `skillplan plan` makes: what it ruled out, and `geometry` off."""

from __future__ import annotations

from fastapi.testclient import TestClient

BODY = {"scenario": "factory_small", "robot": "pr2", "goal": "motor housing on packing table"}


def test_plan_lists_what_the_check_ruled_out(client: TestClient) -> None:
    r = client.post("/api/plan", json=BODY)
    assert r.status_code == 200
    data = r.json()
    assert data["status"] == "unsolvable" and data["geometry"] is True
    assert data["ruled_out"] == [{"robot": "pr2", "object": "box4", "reason": "no IK"}]
    assert data["message"].startswith("motor housing: out of reach of pr2 (no IK)")


def test_geometry_false_is_plan_no_geometry(client: TestClient) -> None:
    data = client.post("/api/plan", json={**BODY, "geometry": False}).json()
    assert data["status"] == "solved" and data["geometry"] is False and data["ruled_out"] == []
