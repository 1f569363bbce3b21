"""The symbolic backend: no physics. A ground-truth world stands for reality; execution applies
a call's declared effects to it; perception copies what the robot would see of it into the
robot's world model. Faults change the ground truth (or what is seen), so the monitoring loop
meets them as it would on a real robot."""

from __future__ import annotations

import logging
import random
from collections.abc import Mapping
from pathlib import Path

from domain.errors import SkillplanError
from domain.store.serialize import load_world_json, save_world_json
from domain.world.entities import InGripper, OnSurface
from domain.world.model import World
from skills.context import Executable, Phase, SkillContext
from skills.effects import apply_effects
from skills.failures import DriveFailed, StepFailed, StepFailure
from skills.faults import Change, Disturbance, Fault, FaultJournal, FaultPlan
from skills.primitives import NavigationResult, NavStatus, Primitives
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome
from skills.symbolic_faults import BEFORE, apply

log = logging.getLogger(__name__)


class SymbolicBackend:
    name = "symbolic"
    checkpoint_suffix = ".json"  # a checkpoint of the truth: the ground-truth world as JSON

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
        self.step = 0  # the run's steps started so far (as KIND@STEP counts them)
        self.events: list[str] = []
        self.journal: FaultJournal = self._keep  # where a fault goes before it applies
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

    def _keep(self, d: Disturbance) -> None:
        """The journal of a backend no run has given one: kept for :meth:`drain_events`."""
        self.events.append(f"{d.kind}: {d.what}")

    # truth -------------------------------------------------------------------------------------
    def checkpoint(self, path: Path) -> None:
        """Save the truth (the ground-truth world) to ``path``."""
        save_world_json(self.truth, path)

    def restore(self, path: Path) -> None:
        """Put the truth back as saved at ``path``."""
        self.truth = load_world_json(path)

    def reapply(self, d: Disturbance) -> None:
        """Make a lasting disturbance's change again (a resume: it fired after the truth
        restored was saved); one of the step in flight is gone with it and is left."""
        if d.lasting:
            apply(self.truth, d)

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
                obj = call.binding["object"]
                origin = self._origin[obj]
                what = f"{obj} slipped from the gripper onto {origin.surface}"
                self._fire(fault, call, Change(obj, None, what))
                self.truth.put_on(obj, origin.surface, origin.local)
        return StepOutcome()

    # faults -----------------------------------------------------------------------------------
    def _before(self, fault: Fault, call: SkillCall) -> None:
        b = call.binding
        if fault.kind == "detection_miss" and b.get("object") in self.truth.objects:
            self._fire(
                fault, call, Change(b["object"], None, f"{b['object']} is not seen this time")
            )
            self._unseen.add(b["object"])
        elif fault.kind == "drive_blocked":
            way = f"the way to {b['station']} is blocked for a while"
            self._fire(fault, call, Change("", None, way))
            self._blocked = True
        elif fault.kind in BEFORE:
            change = BEFORE[fault.kind](self.truth, self.rng, b)
            if change is not None:
                apply(self.truth, self._fire(fault, call, change))

    def _fire(self, fault: Fault, call: SkillCall, change: Change) -> Disturbance:
        """Mark the fault fired and write it to the journal (before the caller applies it)."""
        fault.fired = True
        robot, index = str(call.binding["robot"]), self.faults.index(fault)
        obj = change.object or None  # drive_blocked changes no object
        d = Disturbance(fault.kind, index, self.step, robot, call.skill, obj, *change[1:])
        self.journal(d)
        log.info("fault %s", change.what)
        return d
