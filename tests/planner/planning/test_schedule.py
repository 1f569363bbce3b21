"""Partial order and schedule: every schedule respects every ordering, and every order of the
steps by start time reaches the goal (property tests over generated multi-robot problems)."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from domain.goals.parse import parse_goal
from domain.pddl.export import PlannedAction
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import plan
from planner.planning.check import fault
from planner.planning.schedule import orderings, schedule
from robots.profiles import MODELS
from scenarios.families import Size, generate
from skills.library import planning_schemas

GOAL = "finished pump on packing table and full rotor box on assembly table"


def _instance(seed: int, goals: int):  # type: ignore[no-untyped-def]
    inst = generate("multi-robot", Size(4, 6, goals), MODELS, seed)
    return inst.world, inst.goal


def _valid_in_start_order(world, result) -> bool:  # type: ignore[no-untyped-def]
    """The steps in schedule start order (a staged drive: when it enters; ties: plan order),
    checked by unified-planning's sequential plan validator on the PDDL problem: independent
    of the effects model the schedule was built from."""
    schemas = {a.name: a for a in planning_schemas()}
    steps = sorted(result.schedule.steps, key=lambda s: (s.entry_s or s.start_s, s.index))
    actions = [PlannedAction(schemas[s.call.schema], s.call.binding) for s in steps]
    return fault(world, result.goal, sorted(world.robots), actions) is None


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000), goals=st.integers(1, 3))
def test_schedules_respect_every_ordering(seed: int, goals: int) -> None:
    world, goal_text = _instance(seed, goals)
    goal = parse_goal(goal_text, world)
    result = plan(world, goal, SKILL_PROFILES, routes=ROUTES)
    assert result.solved and result.schedule is not None
    sched = result.schedule
    before = orderings(result.calls)
    for j, preds in before.items():
        s = sched.steps[j]
        enters = s.start_s if s.entry_s is None else s.entry_s
        for i in preds:
            p = sched.steps[i]
            if i in s.released_by:  # it enters once the other one is clear of the station
                assert enters >= p.start_s + s.lag_s(i) - 1e-9
                assert s.lag_s(i) >= 0.0
            elif s.staged and p.robot != s.robot:  # it waits near the station, then enters
                assert enters >= p.end_s - 1e-9
            else:
                assert s.start_s >= p.end_s - 1e-9
    for robot, steps in sched.by_robot().items():  # one robot does one thing at a time
        assert all(a.end_s <= b.start_s + 1e-9 for a, b in itertools.pairwise(steps))
        assert all(st_.robot == robot for st_ in steps)
    assert _valid_in_start_order(world, result)


def test_the_two_robots_overlap_on_factory_small() -> None:
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    result = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES)
    assert result.schedule is not None
    by_robot = result.schedule.by_robot()
    assert set(by_robot) == {"little_helper", "pr2"}
    lh, pr2 = by_robot["little_helper"], by_robot["pr2"]
    assert lh[0].start_s < pr2[-1].end_s and pr2[0].start_s < lh[-1].end_s
    assert result.schedule.makespan_s < 0.75 * result.schedule.cost_s


def test_no_idle_drives_of_the_little_helper() -> None:
    """The issue's plan had the Little Helper drive off-station -> packing -> warehouse for
    nothing; every drive left serves a goal."""
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    for planner in ("pyperplan", "fast-downward", "auto"):
        result = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES, planner=planner)
        robots_that_drive = {
            c.binding["robot"] for c in result.calls if c.skill == "drive_to_station"
        }
        robots_that_pick = {c.binding["robot"] for c in result.calls if c.skill == "pick"}
        assert robots_that_drive <= robots_that_pick, (planner, result.calls)


def test_schedule_of_an_empty_plan() -> None:
    session = open_session("factory_small")
    assert schedule(session.world, ()).makespan_s == 0.0
