"""`bench fleet --backend sim` on one small generated floor: four robots of both models on a
warehouse floor, run in MuJoCo by the executor; every goal reached as planned (executed within
15% of the first plan's makespan), no robot touching another, nothing lost; the steps measure the
robots' duration figures."""

from __future__ import annotations

import pytest

from planner.bench.sim.fleet import SimFloor, format_table, run_floor
from planner.cli import main
from planner.cli.common import EXIT_BAD_INPUT


@pytest.mark.sim
def test_a_four_robot_floor_reaches_its_goals_as_planned_without_contact() -> None:
    row = run_floor(SimFloor(robots=4, goals=4, seed=0))
    assert row.status == "succeeded", row.message
    assert row.reached and row.goals == 4
    assert row.contacts == 0 and row.lost == 0 and row.duplicated == 0
    assert row.executed_s <= 1.15 * row.planned_s, (row.executed_s, row.planned_s)
    table = format_table([row])
    assert "every goal reached on 1/1 floors" in table
    assert {figure for _, figure, _ in row.figures} >= {"pick_s", "place_s", "drive_extra_s"}
    assert "duration figures as the steps took them" in table


def test_replan_timing_is_refused_on_the_sim_backend_with_the_way_out(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["bench", "fleet", "--backend", "sim", "--replan"]) == EXIT_BAD_INPUT
    assert "drop it with --backend sim" in capsys.readouterr().err
