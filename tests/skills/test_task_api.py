"""The paper's task API and its rotor-cap task, on the symbolic backend."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from skill_helpers import symbolic_ctx

from domain.errors import WorldError
from domain.world.entities import OnSurface
from skills.task_api import NoSession, SkillFailed, get_object_id, pick_up, task_session

EXAMPLE = Path(__file__).parents[2] / "examples" / "get_box_of_rotor_caps.py"


def _paper_task():
    spec = importlib.util.spec_from_file_location("paper_task", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.get_box_of_rotor_caps


def test_paper_task_leaves_the_box_on_the_rotor_press_table(rotor):
    ctx, seen = symbolic_ctx(rotor), []
    with task_session(ctx, seen.append):
        _paper_task()()
    assert [r.call.skill for r in seen] == ["drive_to_station", "pick", "place"] * 2
    loc = ctx.world.object("box1").location
    assert isinstance(loc, OnSurface) and loc.surface == "rotor_press_table"
    assert ctx.world.object("box1").location.local.position[:2] == pytest.approx((1.40, 0.25))


def test_paper_task_runs_unchanged_on_the_pr2_except_for_the_platform(rotor_pr2):
    ctx = symbolic_ctx(rotor_pr2)
    with task_session(ctx), pytest.raises(WorldError, match="unknown surface 'platform'"):
        _paper_task()()


def test_get_object_id_near_a_station(rotor):
    with task_session(symbolic_ctx(rotor)):
        assert get_object_id("full rotor box", near="warehouse") == "box1"
        with pytest.raises(WorldError, match="no object 'full rotor box' near"):
            get_object_id("full rotor box", near="rotor press station")


def test_failed_skill_raises_with_its_result(rotor):
    with task_session(symbolic_ctx(rotor)), pytest.raises(SkillFailed) as failed:
        pick_up("box1")
    assert not failed.value.result.ok
    assert "precondition failed" in str(failed.value)


def test_task_functions_need_a_session() -> None:
    with pytest.raises(NoSession, match="skillplan task"):
        pick_up("box1")
