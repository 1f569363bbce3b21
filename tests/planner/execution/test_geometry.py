"""One feasibility check for plan and run: the plan ``plan`` shows is the run's first plan, on
every catalogue goal and on generated layouts; the check on the scenario's kinematic scene
rules out what the sim backend's own probes rule out."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from planner.execution.feasibility import Feasibility
from planner.execution.session import MODELS, SKILL_PROFILES, open_session
from scenarios.catalogue import CATALOGUE, Case
from scenarios.layouts import Rejected, goals, random_layout, to_toml

LAYOUTS = 20


def _steps(calls: list[dict[str, object]]) -> list[tuple[object, object]]:
    """A plan as (skill, robot) per step."""
    return [(c["skill"], c["args"]["robot"]) for c in calls]  # type: ignore[index]


def _first_plan(run_dir: Path) -> dict[str, object]:
    """The run's first plan, as its trace recorded it."""
    events = [json.loads(x) for x in (run_dir / "trace.jsonl").read_text().splitlines() if x]
    return next(e for e in events if e["event"] == "plan" and e["attempt"] == 0)


def _assert_plan_is_first_plan(source: str | Path, goal: str, robot: str | None, out: Path) -> None:
    shown = open_session(source, robot).plan(goal).to_json()
    open_session(source, robot).run(goal, backend="symbolic", run_dir=out)
    first = _first_plan(out)
    assert first["status"] == shown["status"]
    assert _steps(first["plan"]) == _steps(shown["plan"])  # type: ignore[arg-type]


@pytest.mark.parametrize("case", CATALOGUE, ids=lambda c: f"{c.scenario}:{c.goal}:{c.robot}")
def test_plan_is_the_runs_first_plan_on_every_catalogue_goal(case: Case, tmp_path: Path) -> None:
    _assert_plan_is_first_plan(case.scenario, case.goal, case.robot, tmp_path / "run")


def _layout_seeds(n: int) -> list[int]:
    seeds, seed = [], 0
    while len(seeds) < n:
        seed += 1
        try:
            random_layout(seed, MODELS)
        except Rejected:
            continue
        seeds.append(seed)
    return seeds


@pytest.mark.parametrize("seed", _layout_seeds(LAYOUTS))
def test_plan_is_the_runs_first_plan_on_generated_layouts(seed: int, tmp_path: Path) -> None:
    layout = random_layout(seed, MODELS)
    path = tmp_path / f"layout_{seed}.toml"
    path.write_text(to_toml(layout))
    goal = " and ".join(goals(layout, random.Random(seed), 2))
    _assert_plan_is_first_plan(path, goal, None, tmp_path / "run")


def test_sim_and_symbolic_runs_plan_after_the_check_plan_makes(tmp_path: Path) -> None:
    session = open_session("factory_small")
    sim = session.prepare_run("screw box on packing table", run_dir=tmp_path / "sim")
    symbolic = session.prepare_run(
        "screw box on packing table", backend="symbolic", run_dir=tmp_path / "symbolic"
    )
    try:
        assert sim.executor.geometry is session.check()
        assert symbolic.executor.geometry is session.check()
        assert session.check().geometric  # IK and sight on the robots' models
    finally:
        sim.backend.close()
        symbolic.backend.close()


class _Stop(Exception):
    pass


def _stop(*_: object) -> None:
    raise _Stop


def test_a_sim_runs_first_plan_is_the_plan_shown(tmp_path: Path) -> None:
    goal = "motor housing on packing table"  # the PR2 is nearer; its IK does not take the box
    session = open_session("factory_small")
    shown = session.plan(goal).to_json()
    unchecked = session.plan(goal, geometry=False).to_json()
    job = open_session("factory_small").prepare_run(
        goal, backend="sim", perception="geometric", run_dir=tmp_path / "run", progress=_stop
    )
    with pytest.raises(_Stop):  # stopped before its first step: nothing moved
        job.execute()
    first = _first_plan(tmp_path / "run")
    assert _steps(first["plan"]) == _steps(shown["plan"])  # type: ignore[arg-type]
    assert {r for _, r in _steps(shown["plan"])} == {"little_helper"}  # type: ignore[arg-type]
    assert {r for _, r in _steps(unchecked["plan"])} == {"pr2"}  # type: ignore[arg-type]


def _ruled_out(check: Feasibility, source: str | Path) -> set[tuple[str, str, str]]:
    world = open_session(source).world
    check.apply(world, sorted(world.robots))
    return {(v.robot, v.target, v.why) for v in check.ruled_out}


@pytest.mark.parametrize("source", ["factory_small", "factory_trio", "layout"])
def test_the_kinematic_scene_rules_out_what_the_sim_backends_probes_do(
    source: str, tmp_path: Path
) -> None:
    from planner.execution.backends import BackendOptions, make_backend
    from skills.faults import FaultPlan

    if source == "layout":  # one with picks no robot reaches (seed 10: part 3)
        path = tmp_path / "layout.toml"
        path.write_text(to_toml(random_layout(10, MODELS)))
        source = str(path)
    session = open_session(source)
    backend = make_backend("sim", session.world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan()))
    try:
        theirs = Feasibility(SKILL_PROFILES, backend.reach_ik, backend.sight)  # type: ignore[attr-defined]
        mine = _ruled_out(session.check(), source)
        assert mine == _ruled_out(theirs, source)
    finally:
        backend.close()
    assert source != "factory_small" or ("pr2", "box4", "no IK") in mine


def test_the_check_follows_objects_the_world_model_moved() -> None:
    session = open_session("factory_small")
    check = session.check()
    world = session.world.copy()
    check.apply(world, ["pr2"])
    assert ("pr2", "box4") in world.out_of_reach  # the motor housing, deep on its table
    world.put_on_at("box4", "warehouse_table", 0.35, 0.1, 90.0)  # to the near edge
    check.apply(world, ["pr2"])
    assert ("pr2", "box4") not in world.out_of_reach


def test_no_geometry_keeps_the_models_numbers_only() -> None:
    session = open_session("factory_small", "pr2")
    shown = session.plan("motor housing on packing table", geometry=False)
    assert shown.solved and not shown.geometry
    checked = session.plan("motor housing on packing table")
    assert not checked.solved and checked.geometry
    assert checked.message.startswith("motor housing: out of reach of pr2 (no IK)")


def test_the_check_never_steps_the_physics() -> None:
    from planner.execution.geometry import SceneModel

    world = open_session("factory_trio").world
    scene = SceneModel(world, SKILL_PROFILES)
    check = Feasibility(SKILL_PROFILES, scene.reach_ik, scene.sight, sync=scene.sync)
    check.apply(world, sorted(world.robots))
    assert check.calls > 0 and scene.sim_time == 0.0
