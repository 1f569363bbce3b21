"""The temporal export: PDDL 2.1 durative actions whose durations are the skills' duration
models, written by unified-planning's PDDLWriter and read back by its PDDLReader."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest
import unified_planning.model as upm
from unified_planning.io import PDDLReader

from domain.pddl.export import build_problem
from domain.pddl.temporal import IDLE, RESOLUTION, TemporalExport, write_temporal
from planner.execution.session import ROUTES, open_session
from planner.planning.costs import Durations
from planner.planning.temporal import build
from skills.library import planning_schemas

GOAL = "box on press table"


@pytest.fixture(scope="module")
def exported() -> tuple[TemporalExport, Durations]:
    session = open_session("rotor_press")
    export = build_problem(session.world, session.goal(GOAL), planning_schemas(), session.robots)
    durations = Durations(session.world, ROUTES)
    return build(export, durations), durations


@pytest.fixture(scope="module")
def read_back(exported: tuple[TemporalExport, Durations], tmp_path_factory) -> upm.Problem:
    domain, problem = write_temporal(exported[0], tmp_path_factory.mktemp("temporal"))
    assert ":durative-actions" in domain.read_text()
    return PDDLReader().parse_problem(str(domain), str(problem))


def test_every_skill_action_is_durative_after_the_round_trip(
    exported: tuple[TemporalExport, Durations], read_back: upm.Problem
) -> None:
    assert read_back.kind.has_continuous_time()
    durative = {a.name for a in read_back.actions if isinstance(a, upm.DurativeAction)}
    assert durative == set(exported[0].base.schemas)  # the goal bookkeeping stays instantaneous
    assert {"drive_to_station", "pick", "place"} <= durative


def _seconds(problem: upm.Problem, fluent: str, *args: str) -> Fraction:
    f = problem.fluent(fluent)
    value = problem.initial_value(f(*(problem.object(a) for a in args)))
    return Fraction(value.constant_value())


def test_durations_read_back_are_the_skills_models(
    exported: tuple[TemporalExport, Durations], read_back: upm.Problem
) -> None:
    export, durations = exported
    names = export.base.names
    stations = [o.name for o in read_back.objects(read_back.user_type("station"))]
    robot = names.add("little_helper")
    for origin in stations:
        for station in stations:
            binding = {
                "robot": "little_helper",
                "origin": names.ident(origin),
                "station": names.ident(station),
            }
            want = durations.of("drive_to_station", binding)
            got = _seconds(read_back, "duration_drive_to_station", robot, origin, station)
            assert float(got) == pytest.approx(want, abs=float(RESOLUTION) / 2)
    seen = set()
    for surface in (o.name for o in read_back.objects(read_back.user_type("surface"))):
        binding = {"robot": "little_helper", "surface": names.ident(surface)}
        pick = _seconds(read_back, "duration_pick", robot, surface)
        assert float(pick) == pytest.approx(durations.of("pick", binding))
        seen.add(float(pick))
    assert len(seen) == 2  # from a table, from the robot's platform


def _timed(action: upm.DurativeAction) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """Conditions and effects as strings by when they hold / happen (start, whole, end)."""
    conds: dict[str, set[str]] = {}
    for interval, cs in action.conditions.items():
        key = "start" if interval.lower == interval.upper else "whole"
        conds.setdefault(key, set()).update(str(c) for c in cs)
    effs: dict[str, set[str]] = {}
    for timing, es in action.effects.items():
        key = "start" if timing.is_from_start() else "end"
        effs.setdefault(key, set()).update(str(e) for e in es)
    return conds, effs


def test_a_drive_leaves_and_takes_at_start_and_arrives_at_end(read_back: upm.Problem) -> None:
    action = read_back.action("drive_to_station")
    assert isinstance(action, upm.DurativeAction)
    conds, effs = _timed(action)
    r, s, o = (p.name for p in action.parameters)  # robot, station, origin
    assert f"robot_at({r}, {o})" in conds["start"]  # its effects move the robot: at start
    assert f"gripper_empty({r})" in conds["whole"]  # untouched: over the whole drive
    assert f"{IDLE}({r})" in conds["start"]
    assert f"robot_at({r}, {o}) := false" in effs["start"]
    assert f"station_free({s}) := false" in effs["start"]
    assert f"robot_at({r}, {s}) := true" in effs["end"]
    assert f"{IDLE}({r}) := true" in effs["end"]


def test_the_written_domain_says_how_long_each_action_takes(
    exported: tuple[TemporalExport, Durations], tmp_path: Path
) -> None:
    domain, _ = write_temporal(exported[0], tmp_path)
    text = domain.read_text()
    assert "(= ?duration (duration_pick " in text
    assert "(= ?duration (duration_drive_to_station " in text
