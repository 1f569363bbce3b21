"""Traffic among idle robots: an idle robot standing in another robot's approach is moved out of
the way (it parks), and the drive is not retried unchanged."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.goals.parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.failures import DriveFailed
from skills.faults import FaultPlan

FACTORY = Path(__file__).parents[3] / "scenarios" / "bundled" / "factory_small.toml"


@pytest.mark.sim
def test_an_idle_robot_in_the_way_is_moved(tmp_path: Path) -> None:
    text = FACTORY.read_text()
    text = text.replace("start = [1.2, 4.5, 0.0]", "start = [5.0, 3.2, 0.0]")  # little helper
    text = text.replace("start = [4.0, 6.5, 0.0]", "start = [6.75, 1.5, 0.0]")  # pr2, idle
    path = tmp_path / "blocked.toml"
    path.write_text(text)
    session = open_session(path, "little_helper")  # only the little helper acts
    world = session.world
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    result = Executor(world, backend, SKILL_PROFILES, session.robots).run(
        parse_goal("little helper at packing station", world, "little_helper")
    )
    assert result.ok, result.message
    calls = [
        (s.result.call.skill, s.result.call.binding["robot"], s.result.ok) for s in result.steps
    ]
    first = result.steps[0].result
    assert first.call.skill == "drive_to_station"
    assert isinstance(first.failure, DriveFailed) and "pr2" in first.failure.in_way
    assert ("move_aside", "pr2", True) in calls  # the idle PR2 made way
    assert calls[-1] == ("drive_to_station", "little_helper", True)
    assert backend.primitives("pr2").base_pose().distance(world.robot("pr2").pose) < 0.05
