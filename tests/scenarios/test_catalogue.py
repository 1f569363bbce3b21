"""Every catalogue case plans as expected and, when solvable, runs to its goal symbolically."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.executor import Executor
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import plan
from scenarios.catalogue import CATALOGUE, Case
from skills.faults import FaultPlan
from skills.symbolic import SymbolicBackend


@pytest.mark.parametrize("case", CATALOGUE, ids=lambda c: f"{c.scenario}:{c.goal}:{c.robot}")
def test_catalogue_case(case: Case) -> None:
    session = open_session(case.scenario, case.robot)
    goal = parse_goal(case.goal, session.world, session.robots[0] if session.robots else None)
    result = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES, robots=session.robots)
    assert result.solved == case.solvable, result.message
    if not case.solvable:
        return
    if case.steps is not None:
        assert len(result.calls) == case.steps
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, FaultPlan())
    run = Executor(session.world, backend, SKILL_PROFILES, session.robots).run(goal)
    assert run.ok and run.replans == 0, run.message
