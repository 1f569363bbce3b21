"""Every planned skill declares its duration model on the measured figures it names; a drive is
timed by the route model handed in; a planned skill without a model does not load."""

from __future__ import annotations

from typing import Any

import pytest

from domain.actions import ActionSchema, Lit, Param
from domain.errors import BadInputError, SkillplanError
from domain.world.model import World
from domain.world.pose import Pose
from planner.execution.session import open_session
from robots.profiles import MEASURED_BY, PROFILES
from skills.context import SkillContext
from skills.durations import FIGURES, SkillDurations
from skills.library import SKILLS, check_duration_models, planning_schemas
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill, Timing

ROUTE_S = 42.0  # [s] every drive of the test route model


class FixedRoutes:
    """A route model whose every drive takes ``ROUTE_S``; it records what it was asked."""

    def __init__(self) -> None:
        self.asked: list[tuple[str, Pose, Pose]] = []

    def drive_s(self, world: World, robot: str, start: Pose, goal: Pose) -> float:
        self.asked.append((robot, start, goal))
        return ROUTE_S

    def points(
        self, world: World, robot: str, start: Pose, goal: Pose
    ) -> list[tuple[float, float]]:
        return [(float(start.t[0]), float(start.t[1])), (float(goal.t[0]), float(goal.t[1]))]


def test_every_planned_skill_has_a_model_on_measured_figures() -> None:
    planned = {s.skill for s in planning_schemas()}
    assert planned == {"drive_to_station", "pick", "place"}
    for name in planned:
        assert SKILLS[name].figures and set(SKILLS[name].figures) <= set(FIGURES)
    for prof in PROFILES.values():
        assert prof.skill.durations.measured_by == MEASURED_BY


@pytest.mark.parametrize("model", sorted(PROFILES))
@pytest.mark.parametrize("skill", ["pick", "place"])
def test_pick_and_place_take_the_measured_mean(skill: str, model: str) -> None:
    world = open_session("factory_small").world
    robot = next(r.id for r in world.robots.values() if r.model == model)
    prof = PROFILES[model].skill
    table = next(s.id for s in world.surfaces.values() if s.carried_by is None)
    timing = Timing({"robot": robot, "surface": table}, prof, world, FixedRoutes())
    assert SKILLS[skill].duration_s(timing) == prof.durations.figure(f"{skill}_s") > 0


@pytest.mark.parametrize("skill", ["pick", "place"])
def test_pick_and_place_on_a_platform_take_the_platforms_mean(skill: str) -> None:
    """The Little Helper's arm reaches back over its base to its platform: measured apart."""
    world = open_session("factory_small").world
    robot = next(r for r in world.robots.values() if r.model == "little_helper")
    platform = next(s.id for s in world.surfaces.values() if s.carried_by == robot.id)
    prof = PROFILES[robot.model].skill
    timing = Timing({"robot": robot.id, "surface": platform}, prof, world, FixedRoutes())
    seconds = SKILLS[skill].duration_s(timing)
    assert seconds == prof.durations.figure(f"{skill}_platform_s")
    assert seconds != prof.durations.figure(f"{skill}_s")


def test_an_unmeasured_platform_figure_is_the_tables() -> None:
    d = SkillDurations(7.0, 9.0, 2.0, "assumed")
    assert d.figure("pick_platform_s") == 7.0 and d.figure("place_platform_s") == 9.0
    assert d.figure("start_extra_s") == 2.0


@pytest.mark.parametrize("model", sorted(PROFILES))
def test_a_drive_is_the_route_models_time_plus_the_measured_extra(model: str) -> None:
    world = open_session("factory_small").world
    robot = next(r.id for r in world.robots.values() if r.model == model)
    prof, drive, routes = PROFILES[model].skill, SKILLS["drive_to_station"], FixedRoutes()
    figures = prof.durations
    station = {"robot": robot, "origin": "assembly", "station": "packing"}
    start = {"robot": robot, "origin": "off_station", "station": "packing"}
    assert drive.duration_s(Timing(station, prof, world, routes)) == ROUTE_S + figures.drive_extra_s
    assert drive.duration_s(Timing(start, prof, world, routes)) == ROUTE_S + figures.figure(
        "start_extra_s"
    )
    dock = prof.model.base_at(world.stations["packing"].pose)
    assert routes.asked[0] == (robot, prof.model.base_at(world.stations["assembly"].pose), dock)
    assert routes.asked[1] == (robot, world.robot(robot).pose, dock)


def test_a_park_takes_the_measured_leave_and_no_route() -> None:
    world = open_session("factory_small").world
    prof, routes = PROFILES["little_helper"].skill, FixedRoutes()
    park = {"robot": "little_helper", "origin": "packing", "station": "off_station"}
    seconds = SKILLS["drive_to_station"].duration_s(Timing(park, prof, world, routes))
    assert seconds == prof.durations.leave_s + prof.durations.drive_extra_s
    assert routes.asked == []


def test_a_drive_to_where_the_robot_is_takes_nothing() -> None:
    world = open_session("factory_small").world
    here = {"robot": "pr2", "origin": "packing", "station": "packing"}
    prof = PROFILES["pr2"].skill
    assert SKILLS["drive_to_station"].duration_s(Timing(here, prof, world, FixedRoutes())) == 0.0


def test_a_park_costs_the_longest_drive_on_top_in_cost_optimal_search() -> None:
    world = open_session("factory_small").world
    prof, drive = PROFILES["pr2"].skill, SKILLS["drive_to_station"]
    park = {"robot": "pr2", "origin": "packing", "station": "off_station"}
    longest = ROUTE_S + prof.durations.drive_extra_s  # every drive of FixedRoutes is as long
    seconds = drive.duration_s(Timing(park, prof, world, FixedRoutes()))
    assert drive.cost_s(Timing(park, prof, world, FixedRoutes())) == pytest.approx(
        seconds + longest
    )


def test_an_unknown_figure_names_the_known_ones() -> None:
    with pytest.raises(BadInputError, match="pick_s"):
        PROFILES["pr2"].skill.durations.figure("lunch_s")
    with pytest.raises(BadInputError, match="pick_s"):
        PROFILES["pr2"].skill.durations.with_figure("lunch_s", 1.0)


def test_setting_a_figure_changes_that_one_only() -> None:
    durations = SkillDurations(8.0, 9.0, 1.0, "assumed")
    longer = durations.with_figure("start_extra_s", 3.0)
    assert longer.figure("start_extra_s") == 3.0 and longer.figure("drive_extra_s") == 1.0
    assert durations.figure("start_extra_s") == 1.0  # unmeasured: as drive_extra_s


class _Unmodelled(Skill):
    name = "wave"
    schemas = (
        ActionSchema(
            "wave",
            "wave",
            (Param("robot", "robot"),),
            (),
            (Lit("gripper_empty", ("robot",)),),
        ),
    )

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        return SkillCall.make(self.name, "wave", {"robot": ctx.robot})

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        return StepOutcome()


def test_a_planned_skill_without_a_duration_model_does_not_load() -> None:
    with pytest.raises(SkillplanError, match="'wave' may be planned but has no duration model"):
        check_duration_models({"wave": _Unmodelled()})


def test_a_model_on_an_unknown_figure_does_not_load() -> None:
    class Guessed(_Unmodelled):
        figures = ("guess_s",)

        def duration_s(self, t: Any) -> float:
            return 5.0

    with pytest.raises(SkillplanError, match="unknown figures"):
        check_duration_models({"wave": Guessed()})
