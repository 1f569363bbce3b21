"""drive_to_station: station known -> robot at station; capabilities shape its variants."""

from __future__ import annotations

import pytest
from skill_helpers import symbolic_ctx

from domain.errors import WorldError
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
