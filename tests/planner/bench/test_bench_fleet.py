"""`bench fleet` rows on a small generated floor (symbolic): the fleet model's plan against its
bound and the FD driver's, the replan after a failure planned by the fleet model, and the same
floor as a Downward Lab experiment (`--lab`)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from planner.bench.fleet import (
    Floor,
    Settings,
    after_failure,
    floor_world,
    floors,
    format_table,
    measure,
    write,
)
from planner.cli.app import main
from planner.execution.session import ROUTES, SKILL_PROFILES
from planner.planning import plan
from planner.planning.fleet import NAME, covers

FLOOR = Floor(robots=3, goals=3, seed=1)


@pytest.fixture(scope="module")
def row():  # type: ignore[no-untyped-def]
    return measure(FLOOR, Settings(timeout_s=60.0, temporal_timeout_s=0.0, replan=True))


def test_a_row_has_the_model_plan_its_bound_and_the_fd_driver(row) -> None:  # type: ignore[no-untyped-def]
    assert (row.robots, row.goals, row.seed) == (3, 3, 1)
    assert row.planner == NAME
    assert 1 <= row.used <= 3
    assert 0.0 < row.bound_s <= row.makespan_s + 0.1 * row.goals  # the model rounds to 0.1 s
    assert 0.0 <= row.gap < 1.0
    assert not math.isnan(row.fd_makespan_s)
    assert math.isnan(row.temporal_makespan_s)  # not run (temporal timeout 0)


def test_the_replan_after_a_failure_is_the_fleet_model(row) -> None:  # type: ignore[no-untyped-def]
    assert row.replan_planner == NAME
    assert not math.isnan(row.replan_makespan_s)


def test_table_and_files(row, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    text = format_table([row])
    assert "makespan <= 1.25x bound" in text and "replan after a failure" in text
    paths = write([row], tmp_path)
    assert [p.name for p in paths] == ["results.csv", "results.json", "fleet.png"]
    assert all(p.stat().st_size > 0 for p in paths)


def test_the_fleet_model_finishes_transports_under_way() -> None:
    world, goal = floor_world(Floor(robots=2, goals=3, seed=0))
    res = plan(world, goal, SKILL_PROFILES, routes=ROUTES)
    now, remaining = after_failure(world, res)
    held = [r for r in now.robots if now.held_by(r) is not None or _on_platform(now, r)]
    assert held, "the failure should come with a transport under way (another seed?)"
    assert covers(now, goal, sorted(now.robots))
    again = plan(now, goal, SKILL_PROFILES, routes=ROUTES, hint=remaining)
    assert again.planner == NAME  # checked by the plan validator inside
    for r in held:  # it carries on: it does not put down what it holds first
        ours = [c for c in again.calls if c.binding["robot"] == r]
        assert ours and ours[0].binding.get("object") in (None, _held(now, r))


def _on_platform(world, robot: str) -> bool:  # type: ignore[no-untyped-def]
    platform = world.platform_of(robot)
    return bool(platform and world.objects_on(platform.id))


def _held(world, robot: str) -> str:  # type: ignore[no-untyped-def]
    obj = world.held_by(robot)
    if obj is not None:
        return str(obj.id)
    platform = world.platform_of(robot)
    return str(world.objects_on(platform.id)[0].id)


def test_the_lab_experiment_of_a_floor_gives_the_rows_of_bench_fleet(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`bench fleet --lab`: one lab run per floor, its row (the plan is deterministic) that of
    `bench fleet` on the same floor."""
    out = tmp_path / "lab"
    args = ["bench", "fleet", "--robots", "2", "--goals", "2", "--seeds", "1", "--lab"]
    assert main([*args, "--temporal-timeout", "0", "--timeout", "30", "--out", str(out)]) == 0
    data = json.loads((out / "results.json").read_text())
    direct = measure(Floor(2, 2, 0), Settings(timeout_s=30.0, temporal_timeout_s=0.0))
    assert [(r["robots"], r["goals"], r["seed"], r["planner"]) for r in data] == [(2, 2, 0, NAME)]
    assert data[0]["makespan_s"] == pytest.approx(direct.makespan_s)
    assert data[0]["fd_makespan_s"] == pytest.approx(direct.fd_makespan_s)
    assert "LocalEnvironment(processes=1)" in (out / "experiment.py").read_text()
    assert (out / "fleet.png").is_file() and (out / "exp-eval/properties").is_file()
    assert "makespan <= 1.25x bound" in capsys.readouterr().out


def test_a_bench_stopped_part_way_keeps_the_floors_it_finished(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C during the second floor: exit 130, and results.csv/json hold the first floor's
    row (written after each floor, whole or not at all)."""
    import planner.bench.fleet as bench

    measured: list[Floor] = []

    def measure_or_stop(f: Floor, settings: Settings) -> bench.FleetRow:
        if measured:
            raise KeyboardInterrupt
        measured.append(f)
        return measure(f, settings)

    monkeypatch.setattr(bench, "measure", measure_or_stop)
    out = tmp_path / "bench"
    args = ["bench", "fleet", "--robots", "2", "--goals", "2", "--seeds", "2"]
    assert main([*args, "--temporal-timeout", "0", "--out", str(out)]) == 130
    data = json.loads((out / "results.json").read_text())
    assert [(r["robots"], r["goals"], r["seed"]) for r in data] == [(2, 2, 0)]
    assert (out / "results.csv").read_text().count("\n") == 2  # the header and one row
    assert sorted(p.name for p in out.iterdir()) == ["results.csv", "results.json"]


def test_first_seed_starts_the_floors_there() -> None:
    assert [f.seed for f in floors([3], [3], 2, first=7)] == [7, 8]


def test_a_negative_first_seed_is_refused_with_the_way_out(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["bench", "fleet", "--first-seed", "-1"]) == 2
    assert "--first-seed must be >= 0" in capsys.readouterr().err
