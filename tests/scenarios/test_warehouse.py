"""Warehouse floors for the physics: N robots of both models in the aisle, robots + 2 stations,
accepted by the load-time checks, written as scenario files that load back, and goals that the
geometric check before planning accepts."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.world.entities import OnSurface
from planner.bench.sim.layouts import one_robot_feasible
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.session import MODELS, SKILL_PROFILES
from scenarios.checks import check_world
from scenarios.errors import ScenarioError
from scenarios.layouts import to_toml
from scenarios.loader import load_world
from scenarios.warehouse import floor_goals, warehouse
from skills.faults import FaultPlan


@pytest.mark.parametrize(("robots", "seed"), [(4, 0), (4, 1), (6, 0), (6, 1), (10, 2)])
def test_floors_have_n_robots_of_both_models_and_pass_the_checks(
    tmp_path: Path, robots: int, seed: int
) -> None:
    layout = warehouse(robots, seed, MODELS)
    w = layout.world
    check_world(w, "floor", MODELS)
    assert len(w.robots) == robots and len(w.stations) == robots + 2
    models = [r.model for r in w.robots.values()]
    assert (
        models.count("pr2") == robots // 2 and models.count("little_helper") == robots - robots // 2
    )
    assert all(r.station is None for r in w.robots.values())  # all start in the aisle
    tables = [s for s in w.surfaces.values() if s.carried_by is None]
    assert all(w.objects_on(t.id) for t in tables)  # a part on every table
    path = tmp_path / "floor.toml"
    path.write_text(to_toml(layout))
    again = load_world(path, MODELS)  # the load-time checks pass on the file too
    assert sorted(again.robots) == sorted(w.robots)
    for oid in w.objects:
        assert again.object_pose(oid).distance(w.object_pose(oid)) < 1e-5


def test_a_floor_is_the_same_for_a_seed_and_differs_across_seeds() -> None:
    a, b, c = (warehouse(4, s, MODELS) for s in (3, 3, 4))
    assert to_toml(a) == to_toml(b) != to_toml(c)


def test_fewer_than_one_robot_is_refused_with_the_way_out() -> None:
    with pytest.raises(ScenarioError, match="at least 1 robot"):
        warehouse(0, 0, MODELS)


def test_goals_move_distinct_parts_to_other_tables_that_the_geometric_check_accepts() -> None:
    layout = warehouse(4, 5, MODELS)
    w = layout.world
    backend = make_backend("sim", w.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 5))
    try:
        feasible = one_robot_feasible(w.copy(), backend)
        texts = floor_goals(layout, 4, 5, feasible)
    finally:
        backend.close()
    assert len(texts) == 4
    parts = [t.split(" on ")[0] for t in texts]
    targets = [t.split(" on ")[1] for t in texts]
    assert len(set(parts)) == 4 and len(set(targets)) == 4  # one goal onto each table
    for part, label in zip(parts, targets, strict=True):
        loc = w.object(part).location
        assert isinstance(loc, OnSurface) and w.surface(loc.surface).label != label
        table = next(s.id for s in w.surfaces.values() if s.label == label)
        assert feasible(part, table)


def test_goals_keep_to_what_the_check_accepts() -> None:
    layout = warehouse(4, 0, MODELS)
    only = sorted(layout.world.objects)[0]
    texts = floor_goals(layout, 4, 0, lambda part, table: part == only)
    assert len(texts) == 1 and texts[0].startswith(f"{only} on ")
