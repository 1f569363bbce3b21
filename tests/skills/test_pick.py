"""pick (paper Table I) on the symbolic backend: conditions are checked and reported by name."""

from __future__ import annotations

from skill_helpers import symbolic_ctx

from domain.world.pose import Pose
from skills.library import get_skill
from skills.results import Outcome
from skills.task_api import drive_to_station, task_session

PICK = get_skill("pick")


def _at_warehouse(session):
    ctx = symbolic_ctx(session)
    with task_session(ctx):
        drive_to_station("warehouse")
    return ctx


def test_succeeds_and_every_declared_effect_holds(rotor):
    ctx = _at_warehouse(rotor)
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.ok, result.describe()
    assert all(c.ok for c in result.postconditions)
    assert ctx.world.held_by("little_helper").id == "box1"
    names = {c.name for c in result.postconditions}
    assert {"object in gripper", "object not at previous location"} <= names


def test_fails_with_gripper_not_empty(rotor):
    ctx = _at_warehouse(rotor)
    assert PICK.run(ctx, PICK.bind(ctx, object="box1")).ok
    result = PICK.run(ctx, PICK.bind(ctx, object="box2"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["gripper empty"]


def test_fails_when_robot_is_not_at_the_objects_station(rotor):
    ctx = symbolic_ctx(rotor)
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    failed = {c.name for c in result.failed_conditions}
    assert "robot at the object's station" in failed
    assert "object within reach" in failed


def test_object_out_of_reach_is_reported_by_name(rotor):
    ctx = _at_warehouse(rotor)
    # the far corner of the 1.2 x 0.8 m warehouse table is out of the arm's reach
    for world in (ctx.world, ctx.backend.truth):
        world.put_on("box1", "warehouse_table", Pose((1.15, 0.78, 0.05)))
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["object within reach"]
    assert "out of the arm's reach" in result.failed_conditions[0].detail


def test_picks_from_the_robots_own_platform_without_a_station(rotor):
    ctx = symbolic_ctx(rotor)
    for world in (ctx.world, ctx.backend.truth):
        world.put_on_at("box1", "platform", 0.3, 0.55, 0.0)
    call = PICK.bind(ctx, object="box1")
    assert call.schema == "pick_from_platform"
    assert PICK.run(ctx, call).ok
