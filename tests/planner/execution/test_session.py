"""The Python API (``from planner import open_session``): one code path with the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from domain.errors import BadInputError
from planner import open_session
from planner.cli.app import main


def _cli_json(capsys, *argv):  # type: ignore[no-untyped-def]
    code = main(list(argv))
    out, _ = capsys.readouterr()
    return code, json.loads(out)


def _plan_only(data: dict) -> dict:  # type: ignore[type-arg]
    return {k: v for k, v in data.items() if k != "time_s"}


@pytest.mark.parametrize(
    ("scenario", "robot", "goal", "planner"),
    [
        ("rotor_press", None, "box on press table", "auto"),
        ("rotor_press", "pr2", "box on press table", "pyperplan"),
        ("factory_small", None, "a box on the assembly table", "fast-downward"),
    ],
)
def test_the_cli_and_the_api_give_the_same_plan(capsys, scenario, robot, goal, planner):  # type: ignore[no-untyped-def]
    argv = ["plan", scenario, "--goal", goal, "--planner", planner, "--json"]
    if robot:
        argv += ["--robot", robot]
    code, cli = _cli_json(capsys, *argv)
    api = open_session(scenario, robot=robot).plan(goal, planner=planner)
    assert code == 0 and api.solved
    assert _plan_only(api.to_json()) == _plan_only(cli)


def test_plan_with_a_robot_choice_leaves_the_session_as_it_was() -> None:
    s = open_session("rotor_press")
    before = sorted(s.world.robots)
    p = s.plan("box1 on press table", robot="pr2")
    assert p.solved and {c.binding["robot"] for c in p.calls} == {"pr2"}
    assert sorted(s.world.robots) == before


def test_run_reaches_the_goal_and_writes_the_run_folder(tmp_path: Path) -> None:
    s = open_session("rotor_press")
    seen: list[int] = []
    r = s.run(
        "box1 on press table",
        backend="symbolic",
        faults="grasp_slip@2",
        run_dir=tmp_path / "run",
        progress=lambda k, n, call, t: seen.append(k),
    )
    assert r.ok and r.replans == 1 and seen
    assert r.run_dir == tmp_path / "run"
    assert json.loads((tmp_path / "run" / "result.json").read_text()) == json.loads(
        json.dumps(r.to_json())
    )
    assert s.world.object("box1").location.surface == "rotor_press_table"  # type: ignore[union-attr]


def test_export_pddl_uses_the_last_goal(tmp_path: Path) -> None:
    s = open_session("rotor_press")
    with pytest.raises(BadInputError, match="needs a goal"):
        s.export_pddl(tmp_path)
    assert not any(tmp_path.iterdir())
    s.plan("box1 on press table")
    domain, problem = s.export_pddl(tmp_path / "out")
    assert domain.is_file() and "rotor_press_table" in problem.read_text()


def test_the_exported_problem_holds_what_plan_rules_out(tmp_path: Path) -> None:
    """An outside planner given the export solves the problem `plan` solves: the PR2's arm
    reaches no grasp of box4 (the motor housing) from the packing station's dock."""
    s = open_session("factory_small", robot="pr2")
    goal = "motor housing on packing table"
    _, kinematic = s.export_pddl(tmp_path / "geometry", goal)
    _, numbers = s.export_pddl(tmp_path / "numbers", goal, geometry=False)
    assert "(may_reach pr2 box4)" in numbers.read_text()
    assert "(may_reach pr2 box4)" not in kinematic.read_text()
    assert not s.plan(goal).solved


def test_a_prepared_run_has_its_folder_before_it_executes(tmp_path: Path) -> None:
    s = open_session("rotor_press")
    job = s.prepare_run("box1 on press table", backend="symbolic", run_dir=tmp_path / "run")
    assert {p.name for p in (tmp_path / "run").iterdir()} >= {"run.json", "world.sqlite"}
    assert job.steps == [] and not (tmp_path / "run" / "result.json").exists()
    r = job.execute()
    assert r.ok and (tmp_path / "run" / "result.json").is_file() and len(job.steps) == len(r.steps)


def test_a_video_that_cannot_be_recorded_is_refused_before_the_run_folder_is_made(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SKILLPLAN_RENDER", "off")
    s = open_session("rotor_press")
    with pytest.raises(BadInputError, match="SKILLPLAN_RENDER=off"):
        s.run("box1 on press table", run_dir=tmp_path / "run", video=tmp_path / "v.mp4")
    assert not (tmp_path / "run").exists()
