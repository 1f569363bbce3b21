"""pick (paper Table I).

Preconditions: object known in world model, object within reach, gripper empty.
Execution: look at the object where it is believed to be, redetect it and update its pose (not
seen there, also with the arm home, out of the camera's way: it is missing; seen only in part
away from where it was believed: looked at again with the arm home, that view taken; no camera
can be turned to it: the pick fails before the arm moves towards it); open gripper; choose grasp
and pregrasp; planned collision-free motion to the pregrasp; Cartesian motion into the grasp
(distance or contact); close gripper; Cartesian lift normal to the surface.
Postconditions: object in gripper, object not at its previous location.
"""

from __future__ import annotations

from functools import partial
from typing import Any

from domain.actions import ActionSchema, Lit, Param
from domain.errors import WorldError
from domain.world.entities import OnSurface
from domain.world.pose import Pose
from skills import grasps
from skills.checks import OBJECT_WITHIN_REACH
from skills.context import SkillContext
from skills.failures import NOTHING_MOVED, GraspTry, PickFailed, PickFailure
from skills.motion import planned, retreat, tff
from skills.primitives import Approach, ViewStatus, doubted
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill, Timing

LIFT = 0.10  # lift height [m]
ARM_TIMEOUT = 20.0  # planned arm motion, planning + execution [s of simulated time]
CONTACT_FORCE = 15.0  # stop the approach on this contact force [N]

_KNOWN = Lit("on", ("object", "surface"), name="object known in world model")
_REACH = Lit("may_reach", ("robot", "object"), name="object not found out of this robot's reach")
_EMPTY = Lit("gripper_empty", ("robot",), name="gripper empty")
_EFFECTS = (
    Lit("holding", ("robot", "object"), name="object in gripper"),
    Lit("on", ("object", "surface"), False, "object not at previous location"),
    Lit("gripper_empty", ("robot",), False, "gripper not empty"),
)


class Pick(Skill):
    name = "pick"
    figures = ("pick_s", "pick_platform_s")
    duration_params = ("robot", "surface")
    schemas = (
        ActionSchema(
            "pick",
            "pick",
            (
                Param("robot", "robot"),
                Param("object", "item", doc="a previously detected object"),
                Param("surface", "surface", "context", "the surface it rests on"),
                Param("station", "station", "context", "where the robot stands"),
            ),
            (
                Lit("robot_at", ("robot", "station"), name="robot at the object's station"),
                Lit("surface_at", ("surface", "station"), name="surface worked from station"),
                _KNOWN,
                _REACH,
                _EMPTY,
            ),
            _EFFECTS,
        ),
        ActionSchema(
            "pick_from_platform",
            "pick",
            (
                Param("robot", "robot"),
                Param("object", "item", doc="a previously detected object"),
                Param("surface", "surface", "context", "the robot's platform"),
            ),
            (
                Lit("carries", ("robot", "surface"), name="surface is the robot's platform"),
                _KNOWN,
                _EMPTY,
            ),
            (*_EFFECTS, Lit("platform_free", ("surface",), name="room on the platform again")),
        ),
    )
    pre_checks = (OBJECT_WITHIN_REACH,)

    def duration_s(self, t: Timing) -> float:
        """The robot's measured mean ``pick_s`` [s] from a table, ``pick_platform_s`` from its
        platform (a surface the robot carries)."""
        return t.profile.durations.figure("pick_platform_s" if t.on_platform() else "pick_s")

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        obj = ctx.world.object(str(inputs["object"]))
        if not isinstance(obj.location, OnSurface):
            raise WorldError(f"object {obj.id!r} is not resting on a surface; it cannot be picked")
        surface = ctx.world.surface(obj.location.surface)
        args: dict[str, Any] = {"robot": ctx.robot, "object": obj.id, "surface": surface.id}
        if surface.carried_by is not None:
            return SkillCall.make(self.name, "pick_from_platform", args)
        args["station"] = surface.station
        return SkillCall.make(self.name, "pick", args)

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        outcome = self._pick(ctx, call)
        failure = outcome.failure
        if isinstance(failure, PickFailed) and failure.kind not in NOTHING_MOVED:
            self._safe(ctx, 0.0 if failure.kind is PickFailure.NO_PREGRASP_MOTION else LIFT)
        return outcome

    @staticmethod
    def _safe(ctx: SkillContext, lift: float) -> None:
        """After a failed pick: open, let go of the object in the collision model, retreat up
        and to the home posture (the object, if it was lifted, drops back onto the surface)."""
        prims = ctx.primitives
        prims.open_gripper()
        prims.detach()
        retreat(prims, holding=False, lift=lift)
        ctx.world.set_tool(ctx.robot, prims.tool_pose())

    @staticmethod
    def _look(ctx: SkillContext, target: Pose) -> bool:
        """Turn the camera to the object; where the arm is in its way (e.g. carried in front of
        the head), move the arm home (out of the camera's view) and look again."""
        prims = ctx.primitives
        view = prims.look_at(target)
        if view is ViewStatus.BLOCKED and prims.move_arm_posture("home").ok:
            view = prims.look_at(target)
        return view is ViewStatus.IN_VIEW

    def _pick(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        prims, b = ctx.primitives, call.binding
        width = ctx.profile.gripper_max_width
        options = grasps.candidates(ctx.world.object(b["object"]), width, ctx.profile.finger_length)
        looked = self._look(ctx, ctx.world.object_pose(b["object"]))
        seen = {d.object_id: d for d in prims.detect(b["surface"])}
        if b["object"] not in seen and looked and prims.move_arm_posture("home").ok:
            seen = {d.object_id: d for d in prims.detect(b["surface"])}  # the arm hid it?
        if (
            doubted(ctx.world, seen.get(b["object"]), _room(width, options))
            and prims.move_arm_posture("home").ok
        ):
            # seen in part (the arm in front of the camera?) away from where it was believed: a
            # pose from the part seen can be centimetres off (6 cm on a generated floor of six
            # robots, seed 4: an empty grasp and a replan); look again with the arm out of the
            # way and take that view
            again = {d.object_id: d for d in prims.detect(b["surface"])}
            if b["object"] in again:
                seen = again
        if b["object"] not in seen and not looked:
            return _failed(PickFailure.OUT_OF_SIGHT, call)
        if b["object"] not in seen:
            ctx.world.mark_missing(b["object"])  # the camera looked where it should be
            return _failed(PickFailure.NOT_SEEN, call)
        obj = ctx.world.object(b["object"])
        ctx.world.put_on(
            obj.id, b["surface"], ctx.world.surface_pose(b["surface"]).inverse() @ seen[obj.id].pose
        )
        prims.open_gripper()
        if not options:
            return _failed(PickFailure.TOO_WIDE, call)
        tries = []
        ranked = grasps.ranked(seen[obj.id].pose, options, prims.tool_pose())
        k = ctx.attempt % len(ranked)  # after the same failure, start from the next grasp
        for grasp, pose in ranked[k:] + ranked[:k]:
            way_in = Approach((0.0, 0.0, 1.0), grasps.approach(grasp), "tool")
            target = grasps.pregrasp(pose, way_in.distance)
            move = partial(prims.move_arm, target, timeout_s=ARM_TIMEOUT, then=way_in)
            motion = planned(prims, move)
            if motion.ok:
                return self._grasp(ctx, call, grasp, pose)
            tries.append(GraspTry(grasp.name, motion))
        return _failed(PickFailure.NO_PREGRASP_MOTION, call, tries=tuple(tries))

    def _grasp(
        self, ctx: SkillContext, call: SkillCall, grasp: grasps.Grasp, pose: Any
    ) -> StepOutcome:
        prims, b = ctx.primitives, call.binding
        tff(prims, (0.0, 0.0, 1.0), "tool", 0.04, grasps.approach(grasp), CONTACT_FORCE)
        state = prims.close_gripper(ctx.profile.grip_force)
        if not state.holding:
            prims.open_gripper()
            return _failed(PickFailure.EMPTY_GRASP, call, width_m=state.width)
        tool = prims.tool_pose()
        object_in_tool = tool.inverse() @ ctx.world.object_pose(b["object"])
        obj = ctx.world.object(b["object"])
        ctx.world.grasp(obj.id, ctx.robot, object_in_tool)
        ctx.world.set_tool(ctx.robot, tool)
        prims.attach(obj.id, object_in_tool, obj.size)
        lift = tff(prims, (0.0, 0.0, 1.0), "world", 0.05, LIFT)
        if lift.distance < LIFT * 0.8:
            return _failed(PickFailure.LIFT_STOPPED, call, lifted_m=lift.distance, stop=lift.stop)
        return StepOutcome()


def _room(width: float, options: list[grasps.Grasp]) -> float:
    """The room [m] fingers open ``width`` leave beside the object, per side, for its widest
    grasp of ``options`` (a square footprint may be grasped across either side: its heading is
    seen a quarter turn either way); none fits: 0."""
    widest = max((g.width for g in options), default=width)
    return max(0.0, (width - widest) / 2)


def _failed(kind: PickFailure, call: SkillCall, **fields: Any) -> StepOutcome:
    b = call.binding
    return StepOutcome(PickFailed(kind, str(b["object"]), str(b["surface"]), **fields))
