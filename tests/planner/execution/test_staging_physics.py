"""A staged drive in the physics: the PR2 sets off for the assembly station while the Little
Helper still works there, waits near it off the Little Helper's way out, and drives in once
that one has left; no robot touches another."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.faults import FaultPlan

GOAL = "finished pump on packing table and full rotor box on assembly table"


@pytest.mark.sim
def test_the_pr2_waits_near_the_station_and_enters_after_the_little_helper_left() -> None:
    session = open_session("factory_small")
    backend = make_backend(
        "sim", session.world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0)
    )
    try:
        ex = Executor(session.world, backend, SKILL_PROFILES, concurrency="parallel", seed=0)
        run = ex.run(parse_goal(GOAL, session.world))
    finally:
        backend.close()
    assert run.ok, run.message
    assert run.robot_contacts == 0
    sched = run.plans[0].schedule
    assert sched is not None
    staged = [s for s in sched.steps if s.staged]
    assert staged
    calls = [s.result.call for s in run.steps]
    for s in staged:
        step = run.steps[calls.index(s.call)]
        waited = {c.name: c for c in step.result.preconditions}["no other robot at the station"]
        assert waited.ok and waited.detail  # held by the other robot when it set off
        for i in s.released_by:
            other = run.steps[calls.index(sched.steps[i].call)]
            assert other.start_s < step.end_s  # it entered after the other one set off
    assert run.makespan_s <= 80.0  # 145 s one robot at a time, before the schedule
