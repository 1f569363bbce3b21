"""Keyframes of a run where robots work at once: one per step, named by the run's step number
(as steps start), the robot and the skill, none repeated."""

from __future__ import annotations

from pathlib import Path

import pytest

from planner.execution.executor import RunStatus
from planner.execution.session import open_session
from robots.sim.backend import keyframe_name


def test_a_keyframe_name_says_step_robot_and_skill() -> None:
    assert keyframe_name(3, "pr2", "pick") == "03_pr2_pick"


@pytest.mark.sim
def test_three_robots_driving_at_once_leave_three_distinct_keyframes(tmp_path: Path) -> None:
    session = open_session("factory_trio")
    goal = "helper a at warehouse and helper b at press and pr2 at assembly"
    result = session.run(goal, backend="sim", run_dir=tmp_path / "run", video=tmp_path / "v.mp4")
    assert result.status is RunStatus.SUCCEEDED
    names = sorted(p.stem for p in (tmp_path / "run" / "keyframes").glob("*.png"))
    assert [n[:2] for n in names] == ["01", "02", "03"]
    assert {n.split("_", 1)[1] for n in names} == {
        "helper_a_drive_to_station",
        "helper_b_drive_to_station",
        "pr2_drive_to_station",
    }
