"""scan: the initial scene scan that fills the world model from what the robot sees."""

from __future__ import annotations

from typing import Any

from domain.actions import ActionSchema, Param
from domain.entities import InGripper
from skills.context import SkillContext
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill


class Scan(Skill):
    """Detect every object in view and update its pose in the world model. No symbolic effect:
    planners never choose it; the executor and task scripts call it."""

    name = "scan"
    schemas = (ActionSchema("scan", "scan", (Param("robot", "robot"),), (), ()),)

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        return SkillCall.make(self.name, "scan", {"robot": ctx.robot})

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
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
        return StepOutcome()
