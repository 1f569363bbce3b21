"""Goal semantics: every clause holds in the final state, jointly.

Property tests on random worlds (generated logistics problems) and random conjunctions of
existential ("a box among these on table 1"), universal ("these boxes on table 0") and named
("box_1 on the platform", "little_helper at station 2") clauses. The expected outcome comes from
an independent model: the goal is reachable exactly when some final state (each box on one
surface, a platform holding at most one box, each robot at its own station) satisfies every
clause. Every plan found is replayed skill by skill (preconditions checked, declared effects
applied) and must end in a state where every clause holds.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from domain.errors import GoalError
from domain.goals.check import check_consistent
from domain.goals.goal import AnyOf, Clause, Goal
from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem
from domain.predicates import Atom
from domain.world.model import World
from planner import open_session
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PlanResult, PlanStatus, direct, plan, sas
from planner.planning.engines import solve_export
from planner.planning.grounding import ground
from scenarios.generators import logistics
from skills.effects import apply_effects
from skills.library import planning_schemas

FLEETS = (("little_helper",), ("pr2",), ("little_helper", "pr2"))
SETTINGS = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

SCHEMAS = {s.name: s for s in planning_schemas()}  # every action schema by name


@st.composite
def worlds(draw: st.DrawFn, max_stations: int = 3, max_objects: int = 3) -> World:
    fleet = draw(st.sampled_from(FLEETS))
    stations = draw(st.integers(len(fleet) + 1, max(max_stations, len(fleet) + 1)))
    objects = draw(st.integers(2, max_objects))
    seed = draw(st.integers(0, 1000))
    return logistics(stations, objects, 0, MODELS, robots=fleet, seed=seed).world


@st.composite
def goals(draw: st.DrawFn, world: World) -> Goal | None:
    """Existential clauses on distinct surfaces (so that they may need more boxes than there
    are), then universal, named and robot clauses; None when contradictory as written."""
    boxes, surfaces = sorted(world.objects), sorted(world.surfaces)
    drawn: list[Clause] = []
    for surface in draw(st.lists(st.sampled_from(surfaces), min_size=1, max_size=4, unique=True)):
        pool = draw(st.lists(st.sampled_from(boxes), min_size=2, max_size=len(boxes), unique=True))
        drawn.append(AnyOf(tuple(Atom("on", (b, surface)) for b in sorted(pool)), surface))
    for kind in draw(st.lists(st.sampled_from(("all", "named", "robot")), max_size=2)):
        surface = draw(st.sampled_from(surfaces))
        if kind == "robot":
            robot = draw(st.sampled_from(sorted(world.robots)))
            drawn.append(Atom("robot_at", (robot, draw(st.sampled_from(sorted(world.stations))))))
        elif kind == "named":
            drawn.append(Atom("on", (draw(st.sampled_from(boxes)), surface)))
        else:
            pool = draw(st.lists(st.sampled_from(boxes), min_size=2, unique=True))
            drawn += [Atom("on", (b, surface)) for b in sorted(pool)]
    return _goal(world, drawn)


def _goal(world: World, drawn: Sequence[Clause]) -> Goal | None:
    flat: list[Clause] = []
    for clause in drawn:
        if clause not in flat:
            flat.append(clause)
    try:
        check_consistent(flat, world)
    except GoalError:
        return None  # contradictory as written: refused at parse time, not a planning case
    return Goal(tuple(flat))


def reachable(world: World, goal: Goal) -> bool:
    """Whether some final state satisfies every clause (the independent model)."""
    boxes, surfaces = sorted(world.objects), sorted(world.surfaces)
    platforms = {s for s in surfaces if world.surfaces[s].carried_by is not None}
    robots, stations = sorted(world.robots), sorted(world.stations)
    for places in itertools.product(surfaces, repeat=len(boxes)):
        if any(places.count(p) > 1 for p in platforms):
            continue
        for at in itertools.permutations(stations, len(robots)):
            state = {Atom("on", bp) for bp in zip(boxes, places, strict=True)}
            state |= {Atom("robot_at", ra) for ra in zip(robots, at, strict=True)}
            if all(_holds(c, state) for c in goal.clauses):
                return True
    return False


def _holds(clause: Clause, state: set[Atom]) -> bool:
    options = clause.options if isinstance(clause, AnyOf) else (clause,)
    return any(o in state for o in options)


def replay(world: World, result: PlanResult) -> World:
    """The plan replayed by the skills' declarations: each call's declared preconditions must
    hold before it, then its declared effects are applied."""
    end = world.copy()
    for call in result.calls:
        schema = SCHEMAS[call.schema]
        unmet = [a for a in schema.preconditions(call.binding) if not a.holds(end)]
        assert not unmet, f"{call}: preconditions unmet: {unmet}"
        apply_effects(end, schema, call, SKILL_PROFILES)
    return end


@SETTINGS
@given(data=st.data())
def test_every_plan_ends_with_every_clause_true(data: st.DataObject) -> None:
    world = data.draw(worlds())
    goal = data.draw(goals(world))
    if goal is None:
        return
    results = {
        p: plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner=p)
        for p in ("auto", "pyperplan", "fast-downward")
    }
    expected = PlanStatus.SOLVED if reachable(world, goal) else PlanStatus.UNSOLVABLE
    for name, result in results.items():
        assert result.status is expected, f"{name}: {goal.literals}: {result.message}"
        if result.solved:
            end = replay(world, result)
            assert goal.holds(end), f"{name}: unmet at the end: {goal.unmet(end)}"
            assert all(a.holds(end) for a in result.chosen)


@SETTINGS
@given(data=st.data())
def test_fast_downward_and_pyperplan_agree_on_the_compiled_problem(data: st.DataObject) -> None:
    """The engines themselves (no joint-choice precheck) on small worlds, unreachable goals too."""
    world = data.draw(worlds(max_stations=2, max_objects=2))
    goal = data.draw(goals(world))
    if goal is None:
        return
    export = build_problem(world, goal, planning_schemas())
    expected = PlanStatus.SOLVED if reachable(world, goal) else PlanStatus.UNSOLVABLE
    for engine in ("pyperplan", "fast-downward"):
        status, message, _, _ = solve_export(export, engine, 60.0)
        assert status is expected, f"{engine}: {goal.literals}: {message}"
    task = ground(world, goal, planning_schemas())  # auto's own routes, both of them
    assert sas.search(task, 60.0).status == expected.value
    assert direct.in_process(task)[0] == expected.value


@SETTINGS
@given(data=st.data())
def test_more_clauses_than_boxes_is_unreachable(data: st.DataObject) -> None:
    """Existential clauses on distinct surfaces over the same boxes, one clause more than there
    are boxes (some named): no end state has them all, and ``plan`` says so."""
    world = data.draw(worlds(max_stations=4, max_objects=3))
    boxes, surfaces = sorted(world.objects), sorted(world.surfaces)
    n = len(boxes)
    if len(surfaces) <= n:
        return
    chosen = data.draw(
        st.lists(st.sampled_from(surfaces), min_size=n + 1, max_size=n + 1, unique=True)
    )
    named = data.draw(st.integers(0, n - 1))
    clauses: list[Clause] = [Atom("on", (boxes[k], chosen[k])) for k in range(named)]
    clauses += [AnyOf(tuple(Atom("on", (b, s)) for b in boxes), s) for s in chosen[named:]]
    goal = Goal(tuple(clauses))
    assert not reachable(world, goal)
    for name in ("auto", "pyperplan", "fast-downward"):
        result = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner=name)
        assert result.status is PlanStatus.UNSOLVABLE, f"{name}: {goal.literals}"


def test_two_existential_clauses_need_two_boxes() -> None:
    s = open_session("rotor_press")
    result = s.plan("box on press table and box on platform")
    assert result.solved
    end = replay(s.world, result)
    assert goal_holds(s, "box on press table and box on platform", end)
    assert len({a.args[0] for a in result.chosen}) == 2


def goal_holds(s, text: str, world: World) -> bool:  # type: ignore[no-untyped-def]
    return parse_goal(text, s.world).holds(world)


def test_a_combination_no_end_state_satisfies_is_unreachable() -> None:
    result = open_session("rotor_press").plan(
        "box1 on press table and a box on platform and a box on warehouse table"
    )
    assert result.status is PlanStatus.UNSOLVABLE
    assert "at once" in result.message


def test_a_platform_holds_one_object() -> None:
    s = open_session("rotor_press")
    with pytest.raises(GoalError, match="holds one object"):
        s.plan("box1 on platform and box2 on platform")
    assert s.plan("box1 on press table and box2 on press table").solved
