"""Parking: where a robot can stand out of everyone's way (off every station).

Candidates lie behind and beside where the robot stands now (0.8-2.4 m back, up to 2 m aside,
same heading); a candidate is free when the robot's footprint (grown by ``CLEARANCE``) stays on
the floor and off every table, obstacle and station approach (the docking area behind a station
point and the way into it), and far enough from every other robot. Best first: nearest.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from domain.actions import ActionSchema, Param
from domain.pose import Pose
from domain.world import World
from skills.context import SkillContext
from skills.geometry import rectangles_overlap
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill

CLEARANCE = 0.15  # [m] around the footprint
APPROACH = (2.6, 1.0)  # the docking area and the way into it behind a station point [m]
BACK = (0.8, 1.6, 2.4)  # [m]
ASIDE = (0.0, 1.2, -1.2, 2.0, -2.0)  # [m]
PARK_TRIES = 3  # parking spots tried, nearest first


def _rect(center: Pose, size: tuple[float, float]) -> np.ndarray:
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.array(size) / 2
    c, s = math.cos(center.yaw), math.sin(center.yaw)
    return half @ np.array([[c, s], [-s, c]]) + np.array(center.position[:2])


def _blocked(world: World) -> list[np.ndarray]:
    out = [_rect(o.pose, (o.size[0], o.size[1])) for o in world.obstacles.values()]
    for s in world.surfaces.values():
        if s.carried_by is None:
            out.append(_rect(s.origin @ Pose((s.size[0] / 2, s.size[1] / 2, 0.0)), s.size))
    for st in world.stations.values():
        out.append(_rect(st.pose @ Pose((-APPROACH[0] / 2, 0.0, 0.0)), APPROACH))
    return out


def parking_poses(world: World, robot_id: str, profile: RobotProfile) -> list[Pose]:
    """Free parking poses for the robot, nearest first (empty when there is none)."""
    robot = world.robot(robot_id)
    reach = profile.model.reach
    size = reach.footprint if reach is not None else (1.0, 1.0)
    grown = (size[0] + 2 * CLEARANCE, size[1] + 2 * CLEARANCE)
    radius = math.hypot(*grown) / 2
    blocked = _blocked(world)
    others = [r.pose for r in world.robots.values() if r.id != robot_id]
    out = []
    for back in BACK:
        for aside in ASIDE:
            pose = robot.pose @ Pose((-back, aside, 0.0))
            x, y = pose.position[:2]
            if not (
                radius <= x <= world.floor[0] - radius and radius <= y <= world.floor[1] - radius
            ):
                continue
            quad = _rect(pose, grown)
            if any(rectangles_overlap(quad, b) for b in blocked):
                continue
            if any(pose.distance(o) < radius + 0.8 for o in others):
                continue
            out.append(pose)
    return sorted(out, key=lambda p: p.distance(robot.pose))


def park(ctx: SkillContext) -> StepOutcome:
    """Drive the robot to the nearest free parking pose (trying a few)."""
    why = []
    for k, pose in enumerate(parking_poses(ctx.world, ctx.robot, ctx.profile)[:PARK_TRIES]):
        nav = ctx.primitives.navigate(pose)
        if nav.ok:
            return StepOutcome()
        why.append(f"spot {k + 1}: {nav.status.value}: {nav.detail}")
    return StepOutcome("navigate to a parking spot", "; ".join(why) or "no free spot nearby")


class MoveAside(Skill):
    """Make way: an idle robot in another's way drives to a free parking pose. No symbolic
    effect (like scan): planners never choose it; the executor calls it when a drive failed
    because of this robot (a planned move off a station is ``drive_to_station`` with
    ``station = off_station``)."""

    name = "move_aside"
    schemas = (ActionSchema("move_aside", "move_aside", (Param("robot", "robot"),), (), ()),)

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        return SkillCall.make(self.name, "move_aside", {"robot": ctx.robot})

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        if ctx.world.held_by(ctx.robot) is None:
            ctx.primitives.move_arm_posture("transport", timeout_s=20.0)
        return park(ctx)
