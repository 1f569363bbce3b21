"""The least-makespan search: its plans are what the schedule says they are, reach the goal, and
its relaxation (the bench's lower bound) is below the makespan of every plan the planners make."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem
from planner.bench.sim.makespan import LAYOUTS, lower_bound, problems, random_goal
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import costs, optimum, plan
from planner.planning.compose import actions_of
from planner.planning.makespan import _optimal, tasks
from planner.planning.prune import reaches
from skills.library import planning_schemas


@pytest.fixture(autouse=True, scope="module")
def _routes():
    """The modules under test time drives with the route model planning's entries set."""
    with costs.using(ROUTES):
        yield


# generated problems of `bench makespan` (2 and 3 robots, 2 and 3 goals), seeds other than the
# benchmark's
PROBLEMS = list(problems(4, 1000, bundled=False))
SWAP = "box5 on warehouse_table and box1 on assembly_table and box4 on assembly_table"


@pytest.mark.parametrize("k", range(len(PROBLEMS)))
def test_the_optimal_plan_is_scheduled_as_searched_and_reaches_the_goal(k: int) -> None:
    p = PROBLEMS[k]
    goal = parse_goal(p.goal, p.world)
    robots = sorted(p.world.robots)
    init = build_problem(p.world, goal, planning_schemas(), robots).init
    tables = [c.args[1] for c in goal.clauses]  # type: ignore[union-attr]
    sol = optimum.solve(p.world, robots, tasks(p.world, goal), init, tables=tables)
    assert sol is not None and sol.complete
    result = _optimal(p.world, goal, SKILL_PROFILES, robots, 0)
    assert result is not None and result.schedule is not None
    assert result.schedule.makespan_s == pytest.approx(sol.makespan_s, abs=1e-6)
    assert reaches(init, actions_of(result.calls), goal)


@pytest.mark.parametrize("k", range(len(PROBLEMS)))
def test_the_bound_is_below_every_planners_makespan(k: int) -> None:
    p = PROBLEMS[k]
    goal = parse_goal(p.goal, p.world)
    bound = lower_bound(p.world, p.goal)
    assert bound > 0.0
    for engine in ("auto", "pyperplan", "fast-downward-opt"):
        result = plan(p.world, goal, SKILL_PROFILES, routes=ROUTES, planner=engine)
        assert result.solved and result.schedule is not None
        assert result.schedule.makespan_s >= bound - 1e-6, engine
    robots = sorted(p.world.robots)
    init = build_problem(p.world, goal, planning_schemas(), robots).init
    exact = optimum.solve(p.world, robots, tasks(p.world, goal), init)
    assert exact is not None and exact.makespan_s >= bound - 1e-6


def test_robots_that_swap_stations_need_a_detour() -> None:
    """The PR2 carries the pump from the assembly station to the warehouse while the Little
    Helper carries a box the other way: one of them has to make way at a third station."""
    world = open_session("factory_small").world
    goal = parse_goal(SWAP, world)
    robots = sorted(world.robots)
    init = build_problem(world, goal, planning_schemas(), robots).init
    sol = optimum.solve(world, robots, tasks(world, goal), init)
    assert sol is not None
    assert len(set(sol.who)) == 2  # both robots carry
    detours = [s for stays in sol.stays.values() for s in stays if not s.acts]
    assert detours or any(sol.parks.values())
    assert lower_bound(world, SWAP) <= sol.makespan_s + 1e-6


def test_a_clause_true_already_does_not_keep_the_search_out() -> None:
    """As after some steps of a run: the pump is on the assembly table already; the search
    plans the two other clauses and the plan keeps the first one true."""
    world = open_session("factory_small").world
    text = "box5 on assembly_table and box2 on packing_table and box1 on assembly_table"
    goal = parse_goal(text, world)
    robots = sorted(world.robots)
    result = _optimal(world, goal, SKILL_PROFILES, robots, 0)
    assert result is not None and result.schedule is not None
    init = build_problem(world, goal, planning_schemas(), robots).init
    assert reaches(init, actions_of(result.calls), goal)
    assert {c.binding.get("object") for c in result.calls if c.skill == "pick"} == {"box1", "box2"}


@settings(max_examples=8, deadline=None)
@given(
    seed=st.integers(0, 100_000), robots=st.sampled_from(sorted(LAYOUTS)), goals=st.integers(1, 3)
)
def test_the_searched_plan_is_never_below_the_bound(seed: int, robots: int, goals: int) -> None:
    """Random goals on both layouts: the plan the search makes reaches the goal, and the
    relaxation stays below its scheduled makespan."""
    world = open_session(LAYOUTS[robots]).world
    text = random_goal(world, goals, seed)
    goal = parse_goal(text, world)
    result = _optimal(world, goal, SKILL_PROFILES, sorted(world.robots), seed)
    assert result is not None and result.schedule is not None
    init = build_problem(world, goal, planning_schemas(), sorted(world.robots)).init
    assert reaches(init, actions_of(result.calls), goal)
    assert result.schedule.makespan_s >= lower_bound(world, text) - 1e-6
