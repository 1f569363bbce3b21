"""The temporal planner (TAMER through unified-planning) solves rotor_press: a plan of skill
calls that reaches the goal, timed by the schedule module; the engine's own plan keeps each
robot to one skill at a time with the skills' durations; the time limit holds."""

from __future__ import annotations

import itertools

import pytest

from domain.pddl.export import build_problem
from domain.pddl.plans import chosen_options
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import PlanStatus, plan, temporal
from planner.planning.costs import Durations
from skills.library import planning_schemas

GOAL = "box on press table"


def test_the_temporal_planner_solves_rotor_press() -> None:
    session = open_session("rotor_press")
    goal = session.goal(GOAL)
    result = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES, planner="temporal")
    assert result.status is PlanStatus.SOLVED and result.planner == "temporal"
    assert [c.skill for c in result.calls] == [
        "drive_to_station",
        "pick",
        "place",
        "drive_to_station",
        "pick",
        "place",
    ]
    assert result.schedule is not None and result.schedule.makespan_s > 0
    assert "tamer's own schedule: makespan" in result.message


def test_the_engines_plan_reaches_the_goal_one_skill_at_a_time_per_robot() -> None:
    session = open_session("rotor_press")
    goal = session.goal(GOAL)
    export = build_problem(session.world, goal, planning_schemas(), session.robots)
    durations = Durations(session.world, ROUTES)
    problem = temporal.build(export, durations)
    out = temporal.run(problem, timeout_s=120.0)
    assert out.status in temporal.SOLVED
    actions, _ = temporal.read(problem, out)
    assert chosen_options(export.init, actions, goal)  # the existential clause holds at the end
    skills = [t for t in out.plan if t.name in export.schemas]
    for prev, nxt in itertools.pairwise(skills):
        assert nxt.start_s >= prev.start_s + prev.duration_s - 1e-6  # one robot: in sequence
    for t, a in zip(skills, actions, strict=True):
        assert t.duration_s == pytest.approx(durations.of(a.schema.skill, a.binding), abs=0.006)


def test_the_time_limit_stops_the_search() -> None:
    session = open_session("factory_trio")
    goal = session.goal("finished pump on packing table and full rotor box on assembly table")
    result = plan(
        session.world, goal, SKILL_PROFILES, routes=ROUTES, planner="temporal", timeout_s=0.05
    )
    assert result.status is PlanStatus.TIMEOUT
    assert "within 0.05 s" in result.message
