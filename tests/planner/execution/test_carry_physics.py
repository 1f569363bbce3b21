"""A failure in the physics does not hold the other robots up: the replan is made as if their
running steps had ended, they run on into it, and the robot that failed starts again at once."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.faults import parse_faults

GOAL = "finished pump on packing table and full rotor box on assembly table"


@pytest.mark.sim
def test_the_pr2_picks_again_while_the_little_helper_still_drives_from_the_first_plan() -> None:
    session = open_session("factory_small")
    faults = parse_faults("grasp_slip@4")  # the PR2's pick; the Little Helper then drives
    backend = make_backend("sim", session.world.copy(), SKILL_PROFILES, BackendOptions(faults, 0))
    try:
        ex = Executor(session.world, backend, SKILL_PROFILES, concurrency="parallel", seed=0)
        run = ex.run(parse_goal(GOAL, session.world))
    finally:
        backend.close()
    assert run.ok, run.message
    assert run.replans == 1 and run.robot_contacts == 0
    failed = next(s for s in run.steps if not s.result.ok)
    assert failed.result.call.binding["robot"] == "pr2"
    first = [s for s in run.steps if s.attempt == 0 and s.start_s is not None]
    carried = [s for s in first if s.start_s < failed.end_s < s.end_s]  # running at the failure
    assert [s.result.call.binding["robot"] for s in carried] == ["little_helper"]
    again = next(s for s in run.steps if s.attempt == 1 and s.result.call.skill == "pick")
    assert again.result.call.binding["robot"] == "pr2"
    assert again.start_s < carried[0].end_s  # not after the Little Helper's drive ended
    # each step of the replan that shares a station or object with the carried drive waited
    for s in run.steps:
        if s.attempt == 1 and s.start_s is not None:
            b, c = s.result.call.binding, carried[0].result.call.binding
            if {b.get("station"), b.get("object")} - {None} & {c["station"], c["origin"]}:
                assert s.start_s >= carried[0].end_s
