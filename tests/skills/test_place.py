"""place (paper Table II) on the symbolic backend."""

from __future__ import annotations

import numpy as np
import pytest
from skill_helpers import symbolic_ctx

from domain.errors import WorldError
from domain.world.pose import Pose
from skills.placement import BAD_RADIUS, REACH_MARGIN, sample_spot
from skills.results import Outcome
from skills.task_api import SkillFailed, drive_to_station, pick_up, place, task_session


def _holding_box1(session):
    ctx = symbolic_ctx(session)
    with task_session(ctx):
        drive_to_station("warehouse")
        pick_up("box1")
    return ctx


def _offer_only(ctx, table: str, keep: list[np.ndarray]) -> None:
    """Mark every spot of the table's grid farther than the sampler's bad-spot radius (and a
    margin) from ``keep`` as a spot where the place failed: the sampler chooses among those."""
    sx, sy = ctx.world.surface(table).size
    grid = [np.array((x / 40, y / 40)) for x in range(int(sx * 40) + 1) for y in range(int(sy * 40) + 1)]  # fmt: skip
    ctx.world.bad_spots |= {
        (ctx.robot, table, float(p[0]), float(p[1]))
        for p in grid
        if min(np.linalg.norm(p - k) for k in keep) > BAD_RADIUS + 0.03
    }


def _in_table(pose: Pose, point: np.ndarray) -> tuple[float, float]:
    """A world point (x, y) in the frame of the table at ``pose``."""
    p = pose.inverse() @ Pose((float(point[0]), float(point[1]), pose.t[2]))
    return float(p.position[0]), float(p.position[1])


def _nearer(x: float, y: float, a: np.ndarray, b: np.ndarray) -> bool:
    """Whether (x, y) is nearer ``a`` than ``b``."""
    xy = np.array((x, y))
    return bool(np.linalg.norm(xy - a) < np.linalg.norm(xy - b))


def test_places_at_the_given_location_in_the_surface_frame(rotor):
    ctx = _holding_box1(rotor)
    with task_session(ctx):
        result = place("platform", 0.30, 0.55)
    assert result.ok
    assert ctx.world.object("box1").location.local.position[:2] == pytest.approx((0.30, 0.55))
    names = {c.name for c in result.postconditions}
    assert {"gripper empty", "object at correct location", "gripper is away from object"} <= names


def test_fails_when_place_location_is_occupied(rotor):
    ctx = _holding_box1(rotor)
    with task_session(ctx), pytest.raises(SkillFailed) as failed:
        place("warehouse table", 0.87, 0.22)  # box2 stands at (0.85, 0.20)
    result = failed.value.result
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["place location empty"]
    assert "box2" in result.failed_conditions[0].detail


def test_fails_when_place_location_is_out_of_reach(rotor):
    ctx = _holding_box1(rotor)
    with task_session(ctx), pytest.raises(SkillFailed) as failed:
        place("rotor press table", 1.40, 0.25)  # the robot is at the warehouse
    failed_names = [c.name for c in failed.value.result.failed_conditions]
    assert "place location within reach" in failed_names
    assert "robot at the surface's station" in failed_names


def test_fails_off_the_surface(rotor):
    ctx = _holding_box1(rotor)
    with task_session(ctx), pytest.raises(SkillFailed) as failed:
        place("platform", 0.59, 0.69)
    assert "is not on 'platform'" in failed.value.result.failed_conditions[0].detail


def test_needs_an_object_in_the_gripper(rotor):
    ctx = symbolic_ctx(rotor)
    with task_session(ctx), pytest.raises(WorldError, match="holds nothing to place"):
        place("platform", 0.3, 0.55)


def test_placement_sampler_finds_a_free_reachable_spot(rotor):
    ctx = _holding_box1(rotor)
    with task_session(ctx):
        result = place("warehouse table")
    assert result.ok
    assert all(c.ok for c in result.preconditions)


def test_placement_sampler_keeps_inside_the_reach_shells_rim(rotor):
    """Offered a spot on the rim of the reach shell straight ahead (where the sampler looks
    first) and one well inside it off to the side, the sampler takes the one inside: an object
    placed on the rim may be out of the pick's reach from where the robot docks next time."""
    ctx = _holding_box1(rotor)
    world, table = ctx.world, "warehouse_table"
    surface, pose = world.surface(table), world.surface_pose(table)
    shoulder = np.array(ctx.profile.shoulder(world.robot(ctx.robot).pose))
    xs, ys = np.arange(0.0, surface.size[0], 0.025), np.arange(0.0, surface.size[1], 0.025)
    xy = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    local = np.column_stack([xy, np.full(len(xy), 0.05)])
    dist = np.linalg.norm(local @ pose.rotation.T + pose.t - shoulder, axis=1)
    rim = (dist > ctx.profile.reach_max - REACH_MARGIN / 2) & (dist < ctx.profile.reach_max)
    inside = dist < ctx.profile.reach_max - 3 * REACH_MARGIN
    assert rim.any() and inside.any()
    keep = [xy[np.flatnonzero(rim)[len(np.flatnonzero(rim)) // 2]], xy[np.flatnonzero(inside)[0]]]
    _offer_only(ctx, table, keep)
    x, y = sample_spot(ctx, table, world.object("box1"))
    point = pose @ Pose((x, y, 0.05))
    assert np.linalg.norm(point.t - shoulder) <= ctx.profile.reach_max - REACH_MARGIN


def test_placement_sampler_keeps_out_of_the_line_of_sight_to_other_objects(rotor):
    """Offered a spot straight ahead of the robot in front of another object (between it and
    the robot's cameras) and one beside that object, the sampler takes the one beside: the
    object placed in front would hide the other from the robot's cameras."""
    ctx = _holding_box1(rotor)
    world, table = ctx.world, "warehouse_table"
    pose, base = world.surface_pose(table), world.robot(ctx.robot).pose
    ahead = np.array([np.cos(base.yaw), np.sin(base.yaw)])

    def local(point: np.ndarray) -> tuple[float, float]:
        return _in_table(pose, point)

    far = base.t[:2] + ahead * 1.1  # another object far ahead on the table
    world.put_on_at("box2", table, *local(far), 0.0)
    front = local(base.t[:2] + ahead * 0.95)  # between the robot and box2
    side = np.array([-ahead[1], ahead[0]])
    beside = local(base.t[:2] + ahead * 0.95 - side * 0.25)  # box3 stands on the other side
    keep = [np.array(front), np.array(beside)]
    _offer_only(ctx, table, keep)
    x, y = sample_spot(ctx, table, world.object("box1"))
    assert _nearer(x, y, keep[1], keep[0])


def test_placement_sampler_keeps_the_arm_from_reaching_over_other_objects(rotor):
    """Offered a spot behind another object as the arm reaches from its shoulder (the line
    passes over that object) and one beside it, the sampler takes the one beside: the arm
    comes in at about the height of what stands on the table, and its elbow would meet it
    (4 robots seed 19: no IK solution clear of the part the PR2's elbow met)."""
    ctx = _holding_box1(rotor)
    world, table = ctx.world, "warehouse_table"
    pose, base = world.surface_pose(table), world.robot(ctx.robot).pose
    shoulder = np.array(ctx.profile.shoulder(base))[:2]
    ahead = np.array([np.cos(base.yaw), np.sin(base.yaw)])
    side = np.array([-ahead[1], ahead[0]])

    def local(point: np.ndarray) -> tuple[float, float]:
        return _in_table(pose, point)

    reach = 0.6  # a comfortable reach, straight ahead of the shoulder
    world.put_on_at("box2", table, *local(shoulder + ahead * (reach - 0.2)), 0.0)
    over = local(shoulder + ahead * reach)
    beside = local(shoulder + ahead * (reach - 0.05) - side * 0.25)  # box3 is on the other side
    keep = [np.array(over), np.array(beside)]
    _offer_only(ctx, table, keep)
    x, y = sample_spot(ctx, table, world.object("box1"))
    assert _nearer(x, y, keep[1], keep[0])
