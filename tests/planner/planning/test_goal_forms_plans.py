"""Every goal form plans right: property tests on random worlds (generated logistics problems)
with random mixes of the forms said as text (emptiness, collective subjects, a choice of places,
counts, "the other", a robot addressed). The expected outcome comes from an independent model:
the goal is reachable exactly when some final state (each box on one surface, a platform holding
at most one box, each robot at its own station) makes every clause true with different boxes
where the goal says so, nothing on a cleared surface, and each addressed box on a surface its
robot can place on. Every plan is replayed skill by skill by the declared effects and must end
with every clause true; an addressed box is moved by its robot only, and nothing is put on a
cleared table."""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from test_goal_semantics import replay  # the plan replayed by the skills' declarations

from domain.errors import GoalError
from domain.goals.goal import Goal, options_of
from domain.goals.parse import parse_goal
from domain.predicates import Atom
from domain.world.model import World
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PlanStatus, plan
from scenarios.generators import logistics
from skills.library import planning_schemas

FLEETS = (("little_helper",), ("pr2",), ("little_helper", "pr2"))
SETTINGS = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
SCHEMAS = {s.name: s for s in planning_schemas()}


@st.composite
def worlds(draw: st.DrawFn) -> World:
    fleet = draw(st.sampled_from(FLEETS))
    stations = draw(st.integers(len(fleet) + 1, max(3, len(fleet) + 1)))
    objects = draw(st.integers(2, 3))
    seed = draw(st.integers(0, 1000))
    return logistics(stations, objects, 0, MODELS, robots=fleet, seed=seed).world


@st.composite
def clause_texts(draw: st.DrawFn, world: World) -> str:
    """One clause of a random form, said with the world's ids."""
    boxes, robots = sorted(world.objects), sorted(world.robots)
    tables = sorted(s for s, v in world.surfaces.items() if v.carried_by is None)
    surfaces = sorted(world.surfaces)
    one, two = draw(st.sampled_from(tables)), draw(st.sampled_from(surfaces))
    a, b = draw(st.lists(st.sampled_from(boxes), min_size=2, max_size=2, unique=True))
    n = draw(st.integers(1, len(boxes)))
    forms = [
        f"clear {one}",
        f"nothing on {one}",
        f"clear {one} onto {two}",
        f"{a} and {b} on {two}",
        f"{draw(st.sampled_from(robots))}: put {a} on {two}",
        f"{a} on {one} or {two}",
        f"{n} boxes on {two}",
        f"a box on {one} and the other box on {two}",
    ]
    return draw(st.sampled_from(forms))


@st.composite
def goals(draw: st.DrawFn, world: World) -> Goal | None:
    """One to three clauses of random forms; None when refused as written (a contradiction)."""
    texts = draw(st.lists(clause_texts(world), min_size=1, max_size=3))
    try:
        return parse_goal(", ".join(texts), world)
    except GoalError:
        return None


def reachable(world: World, goal: Goal) -> bool:
    """Whether some final state satisfies the goal (the independent model of the module doc)."""
    boxes, surfaces = sorted(world.objects), sorted(world.surfaces)
    platform_of = {s: v.carried_by for s, v in world.surfaces.items() if v.carried_by}
    addressed = dict(goal.handlers)
    for places in itertools.product(surfaces, repeat=len(boxes)):
        if any(places.count(p) > 1 for p in platform_of):
            continue
        if any(p in goal.cleared for p in places):
            continue
        where = dict(zip(boxes, places, strict=True))
        if any(platform_of.get(where[b], r) != r for b, r in addressed.items()):
            continue  # only a platform's own robot places on it
        if _satisfies(goal, {Atom("on", (b, p)) for b, p in where.items()}):
            return True
    return False


def _satisfies(goal: Goal, state: set[Atom]) -> bool:
    true = [[o for o in options_of(c) if o in state] for c in goal.clauses]
    if not all(true):
        return False
    for group in goal.distinct:
        choices = itertools.product(*(true[k] for k in group))
        if not any(len({o.args[0] for o in pick}) == len(group) for pick in choices):
            return False
    return True


@SETTINGS
@given(data=st.data())
def test_every_form_plans_to_an_end_where_every_clause_holds(data: st.DataObject) -> None:
    world = data.draw(worlds())
    goal = data.draw(goals(world))
    event("refused as written" if goal is None else "parsed")
    if goal is None:
        return
    result = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner="auto")
    expected = PlanStatus.SOLVED if reachable(world, goal) else PlanStatus.UNSOLVABLE
    event(expected.value)
    assert result.status is expected, f"{goal.text}: {goal.literals}: {result.message}"
    if not result.solved:
        return
    end = replay(world, result)
    assert goal.holds(end), f"{goal.text}: unmet at the end: {goal.unmet(end)}"
    addressed = dict(goal.handlers)
    for call in result.calls:
        item, robot = call.binding.get("object"), call.binding["robot"]
        assert addressed.get(str(item), robot) == robot, f"{call} moves a box addressed to another"
        if call.skill == "place":
            assert call.binding["surface"] not in goal.cleared, f"{call} puts it on a cleared one"


@settings(max_examples=10, deadline=None, derandomize=True)
@given(data=st.data())
def test_the_pddl_engines_agree_with_the_model(data: st.DataObject) -> None:
    """The exported PDDL (tokens, left-out static facts, platform_free goals) read and solved by
    pyperplan and Fast Downward through unified-planning."""
    world = data.draw(worlds())
    goal = data.draw(goals(world))
    if goal is None:
        return
    expected = PlanStatus.SOLVED if reachable(world, goal) else PlanStatus.UNSOLVABLE
    for name in ("pyperplan", "fast-downward"):
        result = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner=name)
        assert result.status is expected, f"{name}: {goal.text}: {result.message}"
        if result.solved:
            assert goal.holds(replay(world, result)), f"{name}: {goal.text}"
