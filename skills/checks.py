"""The named runtime checks of the skills (paper Tables I and II), evaluated on the world model
after it was refreshed from sensing."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from domain.world.entities import OnSurface
from skills.context import SkillContext
from skills.geometry import fits_on, occupants, place_target
from skills.skill import Check

PLACE_TOLERANCE = 0.02  # [m] "object at correct location"


def _robot_base(ctx: SkillContext) -> Any:
    return ctx.world.robot(ctx.robot).pose


def object_within_reach(ctx: SkillContext, b: Mapping[str, Any]) -> tuple[bool, str]:
    obj_id = b["object"]
    if obj_id not in ctx.world.objects:
        return False, f"object {obj_id!r} is not in the world model"
    p = ctx.world.object_pose(obj_id).t
    ok = ctx.profile.within_reach(_robot_base(ctx), (float(p[0]), float(p[1]), float(p[2])))
    return ok, f"object at ({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}) is out of the arm's reach"


def place_location_within_reach(ctx: SkillContext, b: Mapping[str, Any]) -> tuple[bool, str]:
    obj = ctx.world.object(b["object"])
    surface, x, y = b["surface"], float(b["x"]), float(b["y"])
    if not fits_on(ctx.world, surface, obj, x, y):
        return False, f"({x:.2f}, {y:.2f}) is not on {surface!r} with room for {obj.id!r}"
    p = place_target(ctx.world, surface, obj, x, y).t
    ok = ctx.profile.within_reach(_robot_base(ctx), (float(p[0]), float(p[1]), float(p[2])))
    return ok, f"({x:.2f}, {y:.2f}) on {surface!r} is out of the arm's reach"


def place_location_empty(ctx: SkillContext, b: Mapping[str, Any]) -> tuple[bool, str]:
    obj = ctx.world.object(b["object"])
    hits = occupants(ctx.world, b["surface"], obj, float(b["x"]), float(b["y"]))
    return not hits, f"occupied by {', '.join(hits)}"


def object_at_location(ctx: SkillContext, b: Mapping[str, Any]) -> tuple[bool, str]:
    loc = ctx.world.object(b["object"]).location
    if not isinstance(loc, OnSurface) or loc.surface != b["surface"]:
        return False, f"object is not on {b['surface']!r}"
    dx = loc.local.position[0] - float(b["x"])
    dy = loc.local.position[1] - float(b["y"])
    err = (dx * dx + dy * dy) ** 0.5
    return err <= PLACE_TOLERANCE, f"object is {err * 100:.1f} cm from the place location"


def gripper_away_from_object(ctx: SkillContext, b: Mapping[str, Any]) -> tuple[bool, str]:
    tool = ctx.world.robot(ctx.robot).tool
    if tool is None:
        return False, "the tool pose is unknown"
    d = tool.distance(ctx.world.object_pose(b["object"]))
    need = ctx.profile.finger_length
    return d > need, f"tool is {d:.3f} m from the object (needs > {need:.3f} m)"


OBJECT_WITHIN_REACH = Check("object within reach", object_within_reach)
PLACE_WITHIN_REACH = Check("place location within reach", place_location_within_reach)
PLACE_EMPTY = Check("place location empty", place_location_empty)
OBJECT_AT_LOCATION = Check("object at correct location", object_at_location)
GRIPPER_AWAY = Check("gripper is away from object", gripper_away_from_object)
