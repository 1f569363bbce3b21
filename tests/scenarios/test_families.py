"""Benchmark families: every family's instances are solvable by construction, the unsolvable
flag makes them unsolvable, sizes parse from a SPEC."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PlanStatus, plan
from scenarios.errors import ScenarioError
from scenarios.families import FAMILIES, IDLE, Size, generate, parse_spec


@pytest.mark.parametrize("name", sorted(FAMILIES))
@pytest.mark.parametrize("unsolvable", [False, True])
def test_instances_are_solvable_unless_asked_not_to_be(name: str, unsolvable: bool) -> None:
    inst = generate(name, Size(3, 5, 2), MODELS, seed=3, unsolvable=unsolvable)
    goal = parse_goal(inst.goal, inst.world)
    result = plan(
        inst.world, goal, SKILL_PROFILES, routes=ROUTES, planner="pyperplan", robots=inst.acting
    )
    assert inst.solvable is not unsolvable
    assert result.status is (PlanStatus.UNSOLVABLE if unsolvable else PlanStatus.SOLVED)


def test_the_unsolvable_goal_targets_the_idle_robots_platform() -> None:
    inst = generate("multi-robot", Size(3, 5, 2), MODELS, unsolvable=True)
    assert inst.goal.endswith(f"on {IDLE}_platform")
    assert inst.acting is not None and IDLE not in inst.acting and len(inst.acting) == 2


def test_multi_robot_mixes_a_little_helper_and_a_pr2() -> None:
    inst = generate("multi-robot", Size(3, 5, 2), MODELS)
    assert sorted(r.model for r in inst.world.robots.values()) == ["little_helper", "pr2"]
    assert inst.params["family"] == "multi-robot" and inst.params["size"] == "3x5x2"


def test_same_seed_same_instance() -> None:
    a, b = (generate("logistics", Size(4, 8, 3), MODELS, seed=7) for _ in range(2))
    assert a.goal == b.goal and a.params == b.params


def test_spec_parses_stations_objects_goals() -> None:
    assert parse_spec("3x5x2, 8X20x5") == (Size(3, 5, 2), Size(8, 20, 5))


@pytest.mark.parametrize("spec", ["3x5", "3x5x2,a", "1x5x2", "3x2x5", ""])
def test_bad_spec_names_the_bad_size(spec: str) -> None:
    with pytest.raises(ScenarioError, match="bad size"):
        parse_spec(spec)


def test_unknown_family_lists_the_known_ones() -> None:
    with pytest.raises(ScenarioError, match="logistics, multi-robot, pr2"):
        generate("warehouse", Size(3, 5, 2), MODELS)
