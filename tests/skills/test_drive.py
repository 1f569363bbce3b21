"""drive_to_station: station known -> robot at station; capabilities shape its variants."""

from __future__ import annotations

import pytest
from skill_helpers import symbolic_ctx

from domain.errors import WorldError
from domain.world.pose import Pose
from planner.execution.session import open_session
from skills.drive import waiting_spots
from skills.results import Outcome
from skills.task_api import SkillFailed, drive_to_station, pick_up, task_session


def test_arrives_at_the_station(rotor):
    ctx = symbolic_ctx(rotor)
    with task_session(ctx):
        result = drive_to_station("rotor press station")
    assert result.ok
    assert ctx.world.robot("little_helper").station == "rotor_press_station"
    assert next(c.name for c in result.postconditions) == "robot at station"


def test_unknown_station_names_the_known_ones(rotor):
    ctx = symbolic_ctx(rotor)
    with task_session(ctx), pytest.raises(WorldError, match="warehouse"):
        drive_to_station("paint shop")


def test_little_helper_may_not_drive_holding(rotor):
    ctx = symbolic_ctx(rotor)
    with task_session(ctx):
        drive_to_station("warehouse")
        pick_up("box1")
        with pytest.raises(SkillFailed) as failed:
            drive_to_station("rotor press station")
    result = failed.value.result
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["gripper empty before driving"]


def test_pr2_drives_holding(rotor_pr2):
    ctx = symbolic_ctx(rotor_pr2)
    with task_session(ctx):
        drive_to_station("warehouse")
        pick_up("box1")
        assert drive_to_station("rotor press station").ok
    assert ctx.world.held_by("pr2").id == "box1"


def test_a_staged_drive_waits_on_the_side_it_drives_in_from_not_across_the_table():
    # factory_trio's warehouse: the table stands east of the dock, which is entered from the
    # west. The spots next to the station point lie east of the table, a long way round.
    session = open_session("factory_trio")
    ctx = symbolic_ctx(session, "pr2")
    world, profiles = ctx.world, ctx.backend.profiles
    station = world.station("warehouse").pose
    world.move_robot("helper_a", profiles["little_helper"].model.base_at(station), "warehouse")
    world.move_robot("pr2", Pose.from_xyz_yaw(9.0, 3.0, 0.0, 0.0), None)
    dock = ctx.profile.model.base_at(station)
    way_in = dock @ Pose((-1.0, 0.0, 0.0))  # where the straight approach starts
    spots = waiting_spots(ctx, dock, ())
    assert spots
    assert all(p.distance(way_in) < 2.5 for p in spots), [p.position[:2] for p in spots]
