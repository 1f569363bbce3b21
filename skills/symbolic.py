"""The symbolic backend: no physics. A ground-truth world stands for reality; execution applies
a call's declared effects to it; perception copies what the robot would see of it into the
robot's world model. Faults change the ground truth, so the monitoring loop sees them as it would
on a real robot."""

from __future__ import annotations

import logging
import random
from collections.abc import Mapping
from typing import TYPE_CHECKING

from domain.entities import InGripper, OnSurface
from domain.errors import SkillplanError
from domain.world import World
from skills.context import Phase, SkillContext
from skills.effects import apply_effects
from skills.faults import Fault, FaultPlan
from skills.geometry import occupants
from skills.primitives import Primitives
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome

if TYPE_CHECKING:
    from skills.skill import Skill

log = logging.getLogger(__name__)


class SymbolicBackend:
    name = "symbolic"

    def __init__(
        self,
        truth: World,
        profiles: Mapping[str, RobotProfile],
        faults: FaultPlan | None = None,
        seed: int = 0,
    ) -> None:
        self.truth = truth
        self.profiles = profiles
        self.faults = faults or FaultPlan()
        self.rng = random.Random(seed)
        self.step = 0
        self.events: list[str] = []
        self._origin: dict[str, OnSurface] = {}  # where each held object was picked from

    def primitives(self, robot_id: str) -> Primitives:
        raise SkillplanError("the symbolic backend has no primitives; use --backend sim")

    def sim_time(self) -> float:
        return 0.0

    def close(self) -> None:
        return None

    def drain_events(self) -> list[str]:
        events, self.events = self.events, []
        return events

    # perception -------------------------------------------------------------------------------
    def perceive(self, ctx: SkillContext, call: SkillCall, phase: Phase) -> None:
        """Copy the truth of the robot itself and of every surface it can see into its model."""
        t, b = self.truth, ctx.world
        robot = t.robot(ctx.robot)
        b.move_robot(robot.id, robot.pose, robot.station)
        b.set_tool(robot.id, robot.tool)
        visible = self._visible_surfaces(ctx.robot)
        for obj in t.objects.values():
            loc = obj.location
            if isinstance(loc, InGripper) and loc.robot == ctx.robot:
                b.grasp(obj.id, ctx.robot, loc.grasp)
            elif isinstance(loc, OnSurface) and loc.surface in visible and obj.id in b.objects:
                b.put_on(obj.id, loc.surface, loc.local)
        held = b.held_by(ctx.robot)
        if held is not None and t.held_by(ctx.robot) is None and held.id in t.objects:
            true_loc = t.object(held.id).location
            if isinstance(true_loc, OnSurface):
                b.put_on(held.id, true_loc.surface, true_loc.local)

    def _visible_surfaces(self, robot_id: str) -> set[str]:
        robot = self.truth.robot(robot_id)
        seen = {s.id for s in self.truth.surfaces.values() if s.carried_by == robot_id}
        if robot.station is not None:
            seen |= {s.id for s in self.truth.surfaces_at(robot.station)}
        return seen

    # execution --------------------------------------------------------------------------------
    def execute(self, skill: Skill, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        self.step += 1
        for fault in self.faults.due(self.step, call.skill):
            self._before(fault, call)
        schema = skill.schema(call.schema)
        unmet = [str(a) for a in schema.preconditions(call.binding) if not a.holds(self.truth)]
        if unmet:
            return StepOutcome(f"{call.skill} (symbolic)", "reality disagrees: " + ", ".join(unmet))
        obj_id = call.binding.get("object")
        if obj_id in self.truth.objects:
            loc = self.truth.object(obj_id).location
            if isinstance(loc, OnSurface):
                self._origin[obj_id] = loc
        apply_effects(self.truth, schema, call, self.profiles)
        for fault in self.faults.due(self.step, call.skill):
            self._after(fault, call)
        return StepOutcome()

    # faults -----------------------------------------------------------------------------------
    def _before(self, fault: Fault, call: SkillCall) -> None:
        if fault.kind != "object_displaced":
            return
        obj_id = call.binding["object"]
        loc = self.truth.object(obj_id).location
        if not isinstance(loc, OnSurface):
            return
        spot = self._free_spot(obj_id, loc.surface, loc.local.position[:2])
        if spot is not None:
            self.truth.put_on_at(obj_id, loc.surface, spot[0], spot[1], self.rng.uniform(-0.3, 0.3))
            self._fired(fault, f"{obj_id} displaced on {loc.surface} to {spot}")

    def _after(self, fault: Fault, call: SkillCall) -> None:
        if fault.kind != "grasp_slip":
            return
        b = call.binding
        origin = self._origin[b["object"]]
        self.truth.put_on(b["object"], origin.surface, origin.local)
        self._fired(fault, f"{b['object']} slipped from the gripper onto {b['surface']}")

    def _fired(self, fault: Fault, what: str) -> None:
        fault.fired = True
        self.events.append(f"{fault.kind}: {what}")
        log.info("fault %s", what)

    def _free_spot(
        self, obj_id: str, surface_id: str, avoid: tuple[float, ...]
    ) -> tuple[float, float] | None:
        s, obj = self.truth.surface(surface_id), self.truth.object(obj_id)
        for _ in range(50):
            x = self.rng.uniform(obj.size[0], s.size[0] - obj.size[0])
            y = self.rng.uniform(obj.size[1], s.size[1] - obj.size[1])
            far = abs(x - avoid[0]) + abs(y - avoid[1]) > 0.05
            if far and not occupants(self.truth, surface_id, obj, x, y, gap=0.02):
                return round(x, 3), round(y, 3)
        return None
