"""An idle robot in the only way is moved aside, in the physics, on a generated two-room floor
(scenarios.corridors): the PR2 carrying a part finds no route through the doorway where the
Little Helper stands, the failure names the helper, recovery parks it, and the PR2 then drives
through and places the part."""

from __future__ import annotations

from pathlib import Path

import pytest

from planner.execution.session import open_session
from robots.profiles import MODELS
from scenarios.corridors import GOAL, corridor_layout
from scenarios.layouts import to_toml
from skills.failures import DriveFailed


@pytest.mark.sim
def test_the_idle_helper_in_the_doorway_is_parked_and_the_pr2_goes_through(
    tmp_path: Path,
) -> None:
    scenario = tmp_path / "corridor.toml"
    scenario.write_text(to_toml(corridor_layout(1, MODELS)))
    session = open_session(scenario, "pr2")  # only the PR2 acts; the helper stands idle
    run = session.run(GOAL, backend="sim", run_dir=tmp_path / "run")
    assert run.ok, run.message
    failed = [s.result for s in run.steps if not s.result.ok]
    assert failed and isinstance(failed[0].failure, DriveFailed)
    assert failed[0].failure.in_way == ("helper",)  # named by the route that was not there
    moved = [s.result.call for s in run.steps if s.result.call.skill == "move_aside"]
    assert [c.binding["robot"] for c in moved] == ["helper"]
    assert session.world.object("part1").location.surface == "table_b"  # type: ignore[union-attr]
    assert run.robot_contacts == 0
