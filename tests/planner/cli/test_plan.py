"""`skillplan plan`: the feasibility check a run makes, before planning; --no-geometry."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planner.cli.app import main

UNREACHABLE = (
    "plan",
    "factory_small",
    "--robot",
    "pr2",
    "--goal",
    "motor housing on packing table",
)
# the motor housing lies deep on the warehouse table: the PR2's reach shell takes it, its IK not


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    return code, capsys.readouterr().out


def test_a_robot_that_cannot_reach_is_refused_naming_the_cause(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out = _run(capsys, *UNREACHABLE)
    assert code == 3  # goal unreachable
    assert "unsolvable: motor housing: out of reach of pr2 (no IK)" in out
    assert "pr2: object box4: no IK" in out  # the ruled-out list


def test_json_lists_what_the_check_ruled_out(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = _run(capsys, *UNREACHABLE, "--json")
    data = json.loads(out)
    assert code == 3 and data["status"] == "unsolvable" and data["geometry"] is True
    assert data["ruled_out"] == [{"robot": "pr2", "object": "box4", "reason": "no IK"}]


def test_no_geometry_plans_on_the_models_numbers_alone(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = _run(capsys, *UNREACHABLE, "--no-geometry", "--json")
    data = json.loads(out)
    assert code == 0 and data["geometry"] is False and data["ruled_out"] == []
    assert [s["skill"] for s in data["plan"]][:2] == ["drive_to_station", "pick"]


def test_an_object_over_the_payload_is_ruled_out_even_without_geometry(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    bundled = Path(__file__).parents[3] / "scenarios" / "bundled" / "rotor_press.toml"
    heavy = tmp_path / "heavy.toml"  # the full rotor box at 3 kg: over the PR2's 1.8 kg arm
    heavy.write_text(bundled.read_text().replace("mass = 1.0", "mass = 3.0", 1))
    goal = ("--robot", "pr2", "--goal", "full rotor box on press table", "--json")
    code, out = _run(capsys, "plan", str(heavy), *goal, "--no-geometry")
    data = json.loads(out)
    assert code == 3
    assert data["ruled_out"] == [
        {"robot": "pr2", "object": "box1", "reason": "3.0 kg, over the 1.8 kg arm payload"}
    ]
    assert data["message"].startswith("full rotor box: out of reach of pr2 (3.0 kg, over")
