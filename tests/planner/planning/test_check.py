"""The plan check: unified-planning's sequential plan validator on the goal's PDDL problem; a
problem kept from an earlier check (only its initial state differs) gives the verdicts of a
freshly built one; an existential goal is certified by an option the plan makes true."""

from __future__ import annotations

from unified_planning.engines import ValidationResultStatus
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from domain.goals.goal import Goal
from domain.goals.parse import parse_goal
from domain.pddl.export import PlannedAction, build_problem
from domain.world.model import World
from planner import open_session
from planner.execution.session import ROUTES, SKILL_PROFILES
from planner.planning import PlanResult, plan
from planner.planning.check import fault, forget, problem_of
from planner.planning.engines import bind_plan
from planner.planning.engines import plan as engines_plan
from robots.profiles import MODELS
from scenarios.generators import logistics
from skills.effects import apply_effects
from skills.library import get_skill, planning_schemas


def _floor() -> tuple[World, Goal, list[PlannedAction]]:
    gen = logistics(4, 4, 3, MODELS, ("little_helper", "pr2"), seed=3)
    goal = parse_goal(gen.goal, gen.world)
    res = plan(gen.world, goal, SKILL_PROFILES, routes=ROUTES)
    assert res.solved
    schemas = {s.name: s for s in planning_schemas()}
    return gen.world, goal, [PlannedAction(schemas[c.schema], dict(c.binding)) for c in res.calls]


def _after(world: World, actions: list[PlannedAction], k: int) -> World:
    """``world`` after the first ``k`` steps' declared effects."""
    now = world.copy()
    for call in bind_plan(world, actions, SKILL_PROFILES)[:k]:
        apply_effects(now, get_skill(call.skill).schema(call.schema), call, SKILL_PROFILES)
    return now


def _fresh(world: World, goal: Goal, actions: list[PlannedAction]) -> bool:
    """The verdict of the validator on a problem built for this check alone."""
    export = build_problem(world, goal, planning_schemas(), sorted(world.robots))
    problem = export.problem
    steps = [
        ActionInstance(
            problem.action(a.schema.name),
            [problem.object(export.names.pddl(a.binding[p.name])) for p in a.schema.entity_params],
        )
        for a in actions
    ]
    with PlanValidator(name="sequential_plan_validator") as validator:
        result = validator.validate(problem, SequentialPlan(steps))
    return result.status is ValidationResultStatus.VALID


def test_a_kept_problem_gives_the_verdicts_of_a_fresh_one() -> None:
    world, goal, actions = _floor()
    k = len(actions) // 2
    now = _after(world, actions, k)
    robots = sorted(world.robots)
    cases = [  # alternating worlds: each check after one in the other world
        (world, actions, True),
        (now, actions[k:], True),
        (world, actions[k:], False),  # the rest does not run from the start
        (now, actions, False),  # nor the whole plan from half way
        (world, actions[:-1], False),  # one step short of the goal
        (now, actions[k:], True),
    ]
    for w, steps, expected in cases:
        assert (fault(w, goal, robots, steps) is None) is expected
        assert _fresh(w, goal, steps) is expected


def test_the_kept_problem_has_the_initial_state_of_the_world() -> None:
    world, goal, actions = _floor()
    now = _after(world, actions, len(actions) // 2)
    robots = sorted(world.robots)
    for w in (world, now, world):
        kept = problem_of(w, goal, robots)
        fresh = build_problem(w, goal, planning_schemas(), robots)
        assert kept.init == fresh.init
        true = {str(f) for f, v in kept.problem.explicit_initial_values.items() if v.is_true()}
        assert true == {str(f) for f in fresh.problem.explicit_initial_values}


def test_a_forgotten_problem_is_built_again_with_the_same_verdicts() -> None:
    # a benchmark forgets the kept problems before each planner plans a floor
    world, goal, actions = _floor()
    robots = sorted(world.robots)
    kept = problem_of(world, goal, robots)
    assert problem_of(world, goal, robots) is kept
    forget()
    assert problem_of(world, goal, robots) is not kept
    for steps, expected in ((actions, True), (actions[:-1], False)):
        forget()
        assert (fault(world, goal, robots, steps) is None) is expected


def test_a_static_fact_learned_since_the_last_check_is_checked() -> None:
    """A robot found an object out of its reach (``may_reach``, a static fluent: no action
    changes it) after a check that grounded its pick: the plan that picks it is not valid."""
    world, goal, actions = _floor()
    robots = sorted(world.robots)
    pick = next(a for a in actions if "object" in a.binding and a.schema.skill == "pick")
    learned = world.copy()
    learned.out_of_reach.add((pick.binding["robot"], pick.binding["object"]))
    for w, expected in [(world, True), (learned, False), (world, True)]:
        assert (fault(w, goal, robots, actions) is None) is expected
        assert _fresh(w, goal, actions) is expected


def _steps(res: PlanResult) -> list[PlannedAction]:
    schemas = {s.name: s for s in planning_schemas()}
    return [PlannedAction(schemas[c.schema], dict(c.binding)) for c in res.calls]


def test_an_existential_goal_is_certified_by_an_option_its_plan_makes_true() -> None:
    """ "box on press table": the check certifies the clause by the box the plan chose; a
    chosen box the plan did not move is only a preference, not a verdict; a plan one place
    short is refused, naming the clause's flag."""
    s = open_session("rotor_press")
    goal = parse_goal("box on press table", s.world)
    res = engines_plan(s.world, goal, s.profiles)
    assert res.solved and len(res.chosen) == 1
    robots, actions = sorted(s.world.robots), _steps(res)
    assert fault(s.world, goal, robots, actions, chosen=res.chosen) is None
    other = next(o for o in goal.clauses[0].options if o not in res.chosen)  # type: ignore[union-attr]
    assert fault(s.world, goal, robots, actions, chosen=[other]) is None
    why = fault(s.world, goal, robots, actions[:-1], chosen=res.chosen)
    assert why is not None and "goal_0" in why


def test_a_count_needs_as_many_different_things_certified() -> None:
    """ "two boxes on table 2" of four (a distinct group): the plan that places two is valid,
    one that places one box is refused (its box cannot certify both clauses)."""
    s = open_session("pr2_tabletop")
    goal = parse_goal("two boxes on table 2", s.world)
    assert goal.distinct
    res = engines_plan(s.world, goal, s.profiles)
    assert res.solved and len(res.chosen) == 2
    robots, actions = sorted(s.world.robots), _steps(res)
    assert fault(s.world, goal, robots, actions, chosen=res.chosen) is None
    one = parse_goal("box on table 2", s.world)
    first = engines_plan(s.world, one, s.profiles)
    assert fault(s.world, goal, robots, _steps(first), chosen=first.chosen) is not None


def test_a_plan_that_skips_a_step_names_the_step_that_fails() -> None:
    world, goal, actions = _floor()
    pick = next(i for i, a in enumerate(actions) if a.schema.skill == "pick")
    why = fault(world, goal, sorted(world.robots), actions[:pick] + actions[pick + 1 :])
    assert why is not None and why.startswith("step ")


def test_clauses_of_a_group_whose_first_options_collide_are_certified_by_different_things() -> None:
    """ "a box on a table and another box on table 2": the first option true in the end of both
    clauses can be the same box on table 2; the plan is valid, by two different boxes."""
    s = open_session("pr2_tabletop")
    goal = parse_goal("a box on a table and another box on table 2", s.world)
    res = engines_plan(s.world, goal, s.profiles)
    assert res.solved, res.message
    assert len({a.args[0] for a in res.chosen}) == 2
    assert fault(s.world, goal, sorted(s.world.robots), _steps(res), chosen=()) is None
