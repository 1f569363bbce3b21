"""The symbolic backend: no physics. A ground-truth world stands for reality; execution applies
a call's declared effects to it; perception copies what the robot would see of it into the
robot's world model. Faults change the ground truth (or what is seen), so the monitoring loop
meets them as it would on a real robot."""

from __future__ import annotations

import logging
import random
from collections.abc import Mapping

from domain.errors import SkillplanError
from domain.world.entities import InGripper, OnSurface
from domain.world.model import World
from skills.context import Executable, Phase, SkillContext
from skills.effects import apply_effects
from skills.failures import DriveFailed, StepFailed, StepFailure
from skills.faults import Fault, FaultPlan
from skills.primitives import NavigationResult, NavStatus, Primitives
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome
from skills.symbolic_faults import BEFORE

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
        self._unseen: set[str] = set()  # objects the next perception misses (detection_miss)
        self._blocked = False  # the next drive is blocked (drive_blocked)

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
        if phase == "pre":
            self.step += 1
            for fault in self.faults.due(self.step, call.skill):
                self._before(fault, call)
        t, b = self.truth, ctx.world
        robot = t.robot(ctx.robot)
        b.move_robot(robot.id, robot.pose, robot.station)
        b.set_tool(robot.id, robot.tool)
        visible = self._visible_surfaces(ctx.robot)
        for obj in t.objects.values():
            loc = obj.location
            if obj.id not in b.objects or obj.id in self._unseen:
                continue
            if isinstance(loc, InGripper) and loc.robot == ctx.robot:
                b.grasp(obj.id, ctx.robot, loc.grasp)
            elif isinstance(loc, OnSurface) and loc.surface in visible:
                b.put_on(obj.id, loc.surface, loc.local)
        for obj in list(b.objects.values()):
            if self._lost_from_view(obj.id, b, visible):
                b.mark_missing(obj.id)
        self._unseen.clear()

    def _lost_from_view(self, obj_id: str, belief: World, visible: set[str]) -> bool:
        """Believed on a surface in view, but not seen there."""
        loc = belief.object(obj_id).location
        if not isinstance(loc, OnSurface) or loc.surface not in visible:
            return False
        true = self.truth.objects.get(obj_id)
        seen_there = true is not None and true.location == OnSurface(loc.surface, loc.local)
        return not seen_there or obj_id in self._unseen

    def _visible_surfaces(self, robot_id: str) -> set[str]:
        robot = self.truth.robot(robot_id)
        seen = {s.id for s in self.truth.surfaces.values() if s.carried_by == robot_id}
        if robot.station is not None:
            seen |= {s.id for s in self.truth.surfaces_at(robot.station)}
        return seen

    # execution --------------------------------------------------------------------------------
    def execute(self, skill: Executable, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        b = call.binding
        if call.skill == "drive_to_station" and self._blocked:
            self._blocked = False
            way = f"the way to {b['station']} is blocked"
            nav = NavigationResult(NavStatus.BLOCKED, detail=way)
            return StepOutcome(DriveFailed.of_nav(ctx.robot, str(b["station"]), nav))
        schema = skill.schema(call.schema)
        unmet = tuple(str(a) for a in schema.preconditions(b) if not a.holds(self.truth))
        if unmet:
            kind = StepFailure.REALITY_DISAGREES
            return StepOutcome(StepFailed(kind, call.skill, ctx.robot, unmet))
        obj_id = call.binding.get("object")
        if obj_id in self.truth.objects:
            loc = self.truth.object(obj_id).location
            if isinstance(loc, OnSurface):
                self._origin[obj_id] = loc
        apply_effects(self.truth, schema, call, self.profiles)
        for fault in self.faults.due(self.step, call.skill):
            if fault.kind == "grasp_slip":
                origin = self._origin[call.binding["object"]]
                self.truth.put_on(call.binding["object"], origin.surface, origin.local)
                self._fired(
                    fault,
                    f"{call.binding['object']} slipped from the gripper onto {origin.surface}",
                )
        return StepOutcome()

    # faults -----------------------------------------------------------------------------------
    def _before(self, fault: Fault, call: SkillCall) -> None:
        b = call.binding
        if fault.kind == "detection_miss" and b.get("object") in self.truth.objects:
            self._unseen.add(b["object"])
            self._fired(fault, f"{b['object']} is not seen this time")
        elif fault.kind == "drive_blocked":
            self._blocked = True
            self._fired(fault, f"the way to {b['station']} is blocked for a while")
        elif fault.kind in BEFORE:
            what = BEFORE[fault.kind](self.truth, self.rng, b)
            if what is not None:
                self._fired(fault, what)

    def _fired(self, fault: Fault, what: str) -> None:
        fault.fired = True
        self.events.append(f"{fault.kind}: {what}")
        log.info("fault %s", what)
