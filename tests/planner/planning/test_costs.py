"""Durations as action costs: looked up through the skill library (planner/ names no skill),
the PDDL export with `:action-costs`, a cost-optimal plan that minimises the sum of durations,
and the route model handed in."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from domain.errors import SkillplanError
from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem, write_pddl
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import costs, plan
from planner.planning.costs import Durations
from skills.library import SKILLS, planning_schemas
from skills.results import SkillCall
from skills.skill import Timing

GOAL = "finished pump on packing table and full rotor box on assembly table"
PLANNER = Path(__file__).resolve().parents[3] / "planner"
# Files that still name skills, each for a reason outside durations; a file leaves this list
# when its reason goes, and no other file may start naming skills.
NAMING = {
    # the modules the CP-SAT allocation and schedule replace (issue 21): they build actions by
    # skill name until they are deleted or rewritten
    "planning/optimum.py": "replaced by CP-SAT",
    "planning/compose.py": "replaced by CP-SAT",
    "planning/traffic.py": "replaced by CP-SAT",
    "planning/makespan.py": "replaced by CP-SAT",
    # recovery and the reach checks call and inspect particular skills (not their durations)
    "execution/recovery.py": "recovery calls scan, move_aside, drive",
    "execution/feasibility.py": "pick and place reach marks",
    # benchmark reports: labels and per-skill columns of measured runs
    "bench/sim/trials.py": "per-skill medians",
    "bench/sim/reliability.py": "faults by the skill they hit",
    "bench/sim/makespan.py": "plot colours per skill",
}


def _names_in(path: Path) -> list[str]:
    """The skill library's names (and schema names) quoted in a source file."""
    names = set(SKILLS) | {s.name for skill in SKILLS.values() for s in skill.schemas}
    text = path.read_text()
    return sorted(n for n in names if re.search(rf"[\"']{re.escape(n)}[\"']", text))


def test_planner_holds_no_skill_names() -> None:
    found = {
        str(p.relative_to(PLANNER)): _names_in(p)
        for p in PLANNER.rglob("*.py")
        if str(p.relative_to(PLANNER)) not in NAMING
    }
    assert {p: n for p, n in found.items() if n} == {}


def test_the_name_check_finds_a_quoted_skill_name(tmp_path: Path) -> None:
    src = tmp_path / "m.py"
    src.write_text('if skill == "pick":\n    pass\n')
    assert _names_in(src) == ["pick"]


def test_costs_know_no_parking_special_case() -> None:
    text = (PLANNER / "planning" / "costs.py").read_text()
    assert "OFF_STATION" not in text and "off_station" not in text


def test_a_duration_is_the_skills_own_model() -> None:
    world = open_session("factory_small").world
    binding = {"robot": "pr2", "origin": "assembly", "station": "packing"}
    drive = SKILLS["drive_to_station"]
    own = drive.duration_s(Timing(binding, SKILL_PROFILES["pr2"], world, ROUTES))
    assert Durations(world, ROUTES).of("drive_to_station", binding) == own > 0


def test_a_longer_drive_takes_longer() -> None:
    world = open_session("factory_small").world
    d = Durations(world, ROUTES)
    near = d.of("drive_to_station", {"robot": "pr2", "origin": "assembly", "station": "packing"})
    far = d.of("drive_to_station", {"robot": "pr2", "origin": "warehouse", "station": "packing"})
    assert 0 < near < far


def test_timing_a_drive_without_a_route_model_says_how_to_hand_one_in() -> None:
    world = open_session("factory_small").world
    binding = {"robot": "pr2", "origin": "assembly", "station": "packing"}
    with pytest.raises(SkillplanError, match="routes="):
        costs.duration_s(world, "drive_to_station", binding)
    with costs.using(ROUTES):
        assert costs.duration_s(world, "drive_to_station", binding) > 0


def test_an_unknown_skill_is_an_error_not_a_flat_guess() -> None:
    world = open_session("factory_small").world
    with pytest.raises(SkillplanError, match="known skills"):
        Durations(world, ROUTES).of("teleport", {"robot": "pr2"})


def test_pddl_has_action_costs(tmp_path: Path) -> None:
    world = open_session("factory_small").world
    export = build_problem(world, parse_goal(GOAL, world), planning_schemas())
    Durations(world, ROUTES).add_costs(export)
    domain, problem = write_pddl(export, tmp_path)
    assert ":action-costs" in domain.read_text()
    assert "total-cost" in domain.read_text() and "total-cost" in problem.read_text()


def test_cost_optimal_plan_minimises_the_sum_and_auto_the_makespan() -> None:
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    opt = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES, planner="fast-downward-opt")
    auto = plan(session.world, goal, SKILL_PROFILES, routes=ROUTES)
    assert opt.schedule is not None and auto.schedule is not None
    d = Durations(session.world, ROUTES)
    assert d.total_s(opt.calls) <= d.total_s(auto.calls) + 1e-6
    assert auto.schedule.makespan_s < opt.schedule.makespan_s


def test_a_drive_after_a_park_is_estimated_from_where_the_robot_parked() -> None:
    """The parking spot is just off the station the robot backed out of, not where it stood
    when the plan began: the drive on from it takes about the drive from that station."""
    world = open_session("factory_small").world
    d, lh, off = Durations(world, ROUTES), "little_helper", "off_station"
    drive = "drive_to_station"
    calls = [
        SkillCall.make(drive, drive, {"robot": lh, "station": "packing", "origin": off}),
        SkillCall.make(drive, "park", {"robot": lh, "station": off, "origin": "packing"}),
        SkillCall.make(drive, drive, {"robot": lh, "station": "warehouse", "origin": off}),
    ]
    first, _park, on = d.plan_s(calls)
    from_start = d.of(drive, dict(calls[2].binding))
    from_packing = d.of(drive, {"robot": lh, "station": "warehouse", "origin": "packing"})
    assert first == pytest.approx(d.of(drive, dict(calls[0].binding)))
    assert on == pytest.approx(from_packing)
    assert on != pytest.approx(from_start)
