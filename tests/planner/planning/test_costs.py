"""Durations as action costs: the measured figures, the PDDL export with `:action-costs`, and a
cost-optimal plan that minimises the sum of durations."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem, write_pddl
from planner.execution.session import SKILL_PROFILES, open_session
from planner.planning import plan
from planner.planning.costs import add_costs, duration_s, total_s
from robots.profiles import PROFILES
from skills.library import planning_schemas

GOAL = "finished pump on packing table and full rotor box on assembly table"


def test_measured_figures_name_their_command() -> None:
    for prof in PROFILES.values():
        assert "skillplan bench trials" in prof.durations.measured_by
        assert prof.durations.pick_s > 0 and prof.durations.place_s > 0


def test_a_longer_drive_takes_longer() -> None:
    world = open_session("factory_small").world
    near = duration_s(
        world, "drive_to_station", {"robot": "pr2", "origin": "assembly", "station": "packing"}
    )
    far = duration_s(
        world, "drive_to_station", {"robot": "pr2", "origin": "warehouse", "station": "packing"}
    )
    assert 0 < near < far


def test_pddl_has_action_costs(tmp_path: Path) -> None:
    world = open_session("factory_small").world
    export = build_problem(world, parse_goal(GOAL, world), planning_schemas())
    add_costs(export, world)
    domain, problem = write_pddl(export, tmp_path)
    assert ":action-costs" in domain.read_text()
    assert "total-cost" in domain.read_text() and "total-cost" in problem.read_text()


def test_cost_optimal_plan_minimises_the_sum_and_auto_the_makespan() -> None:
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    opt = plan(session.world, goal, SKILL_PROFILES, planner="fast-downward-opt")
    auto = plan(session.world, goal, SKILL_PROFILES)
    assert opt.schedule is not None and auto.schedule is not None
    assert total_s(session.world, opt.calls) <= total_s(session.world, auto.calls) + 1e-6
    assert auto.schedule.makespan_s < opt.schedule.makespan_s


def test_a_drive_after_a_park_is_estimated_from_where_the_robot_parked() -> None:
    """The parking spot is just off the station the robot backed out of, not where it stood
    when the plan began: the drive on from it takes about the drive from that station."""
    from planner.planning.costs import plan_durations_s
    from skills.results import SkillCall

    world = open_session("factory_small").world
    lh = "little_helper"
    calls = [
        SkillCall.make(
            "drive_to_station",
            "drive_to_station",
            {"robot": lh, "station": "packing", "origin": "off_station"},
        ),
        SkillCall.make(
            "drive_to_station", "park", {"robot": lh, "station": "off_station", "origin": "packing"}
        ),
        SkillCall.make(
            "drive_to_station",
            "drive_to_station",
            {"robot": lh, "station": "warehouse", "origin": "off_station"},
        ),
    ]
    first, _park, on = plan_durations_s(world, calls)
    from_start = duration_s(world, "drive_to_station", dict(calls[2].binding))
    from_packing = duration_s(
        world, "drive_to_station", {"robot": lh, "station": "warehouse", "origin": "packing"}
    )
    assert first == pytest.approx(duration_s(world, "drive_to_station", dict(calls[0].binding)))
    assert on == pytest.approx(from_packing)
    assert on != pytest.approx(from_start)
