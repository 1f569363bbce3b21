"""A failure in the physics does not hold the other robots up: the replan is made as if their
running steps had ended, they run on into it, and the robot that failed starts again at once."""

from __future__ import annotations

from pathlib import Path

import pytest

from planner.execution.session import open_session

GOAL = "finished pump on packing table and full rotor box on assembly table"


@pytest.mark.sim
def test_the_pr2_picks_again_while_the_little_helper_still_drives_from_the_first_plan(
    tmp_path: Path,
) -> None:
    # the PR2's pick slips (step 4); the Little Helper is then driving
    run = open_session("factory_small").run(
        GOAL, backend="sim", faults="grasp_slip@4", run_dir=tmp_path / "run"
    )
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
