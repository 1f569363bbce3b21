"""scan: the scene scan that fills the world model from what the robot sees; ``scan_from_back``
looks again from a step back (what lies right under a docked robot's camera, e.g. at a table's
near edge, comes into view), then returns to where it stood.

At a station the scan looks over every surface worked from there: the camera is turned
(``look_at``) to each point of a grid over each top, ``LOOK_SPACING`` apart, that is not in view
yet, and what it sees there is detected. A fixed camera cannot turn: it sees what it sees.
"""

from __future__ import annotations

import math
from typing import Any

from domain.actions import ActionSchema, Param
from domain.world.entities import InGripper
from domain.world.pose import Pose
from skills.context import SkillContext
from skills.failures import ScanFailed, ScanFailure
from skills.primitives import ViewStatus
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill

LOOK_SPACING = 0.2  # [m] between the points a scan looks at on a surface (modelling choice: with
# the points already in view skipped, a fine grid costs few turns; on the bundled 1.2 x 0.7 m
# table a pan/tilt camera then sees every 10 cm cell, also with the arm in the transport posture)


class Scan(Skill):
    """Detect every object in view and update its pose in the world model. No symbolic effect:
    planners never choose it; the executor and task scripts call it."""

    name = "scan"
    schemas = (
        ActionSchema("scan", "scan", (Param("robot", "robot"),), (), ()),
        ActionSchema(
            "scan_from_back",
            "scan",
            (Param("robot", "robot"), Param("back", "number", doc="[m] backwards, then back")),
            (),
            (),
        ),
    )

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        if inputs.get("back"):
            args = {"robot": ctx.robot, "back": float(inputs["back"])}
            return SkillCall.make(self.name, "scan_from_back", args)
        return SkillCall.make(self.name, "scan", {"robot": ctx.robot})

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        if call.schema != "scan_from_back":
            self._update(ctx)
            return StepOutcome()
        prims = ctx.primitives
        here = prims.base_pose()
        if prims.navigate(here @ Pose((-float(call.binding["back"]), 0.0, 0.0))).ok:
            self._update(ctx)
        nav = prims.navigate(here)
        if not nav.ok:
            return StepOutcome(ScanFailed(ScanFailure.NOT_BACK, ctx.robot, nav))
        return StepOutcome()

    @staticmethod
    def _update(ctx: SkillContext) -> None:
        prims = ctx.primitives
        seen, homed = list(prims.detect(None)), prims.gripper_state().holding
        for point in look_points(ctx):
            if prims.in_view(point):
                continue
            view = prims.look_at(point)
            if view is ViewStatus.BLOCKED and not homed:  # the arm in the camera's way: home
                homed = True  # once, and only with an empty gripper
                view = prims.look_at(point) if prims.move_arm_posture("home").ok else view
            if view is ViewStatus.IN_VIEW:
                seen += prims.detect(None)
        for d in seen:
            known = ctx.world.objects.get(d.object_id)
            # a held object is not on a surface: the backend reconciles grippers and detections
            if (
                known is not None
                and d.surface is not None
                and not isinstance(known.location, InGripper)
            ):
                local = ctx.world.surface_pose(d.surface).inverse() @ d.pose
                ctx.world.put_on(d.object_id, d.surface, local)


def look_points(ctx: SkillContext) -> list[Pose]:
    """The points (world) of a grid over each surface worked from the robot's station, at most
    ``LOOK_SPACING`` apart, in the middle of their cells; none away from a station."""
    station = ctx.world.robot(ctx.robot).station
    if station is None:
        return []
    out = []
    for s in ctx.world.surfaces_at(station):
        corner = ctx.world.surface_pose(s.id)
        nx, ny = (max(1, math.ceil(length / LOOK_SPACING)) for length in s.size)
        for i in range(nx):
            for j in range(ny) if i % 2 == 0 else reversed(range(ny)):  # a serpentine sweep
                x, y = s.size[0] * (i + 0.5) / nx, s.size[1] * (j + 0.5) / ny
                out.append(corner @ Pose((x, y, 0.0)))
    return out
