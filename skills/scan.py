"""scan: the scene scan that fills the world model from what the robot sees; ``scan_from_back``
looks again from a step back (what lies right under a docked robot's camera, e.g. at a table's
near edge, comes into view), then returns to where it stood."""

from __future__ import annotations

from typing import Any

from domain.actions import ActionSchema, Param
from domain.entities import InGripper
from domain.pose import Pose
from skills.context import SkillContext
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill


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
            return StepOutcome("return to where it stood", f"{nav.status.value}: {nav.detail}")
        return StepOutcome()

    @staticmethod
    def _update(ctx: SkillContext) -> None:
        for d in ctx.primitives.detect(None):
            known = ctx.world.objects.get(d.object_id)
            # a held object is not on a surface: the backend reconciles grippers and detections
            if (
                known is not None
                and d.surface is not None
                and not isinstance(known.location, InGripper)
            ):
                local = ctx.world.surface_pose(d.surface).inverse() @ d.pose
                ctx.world.put_on(d.object_id, d.surface, local)
