"""place (paper Table II).

Parameters: a surface and an (x, y) location [m] in its frame (the placement sampler picks one
when a plan, not a task script, places the object).
Preconditions: surface known in world model, place location within reach, object in gripper,
place location empty.
Execution: calculate the pre-place and place poses; planned collision-free motion to the
pre-place pose; Cartesian motion down to contact; open gripper; Cartesian motion away from the
object (further than the finger length); detach; look at the place spot.
Postconditions: gripper empty, object at the location (within 2 cm), gripper away from object.
"""

from __future__ import annotations

from typing import Any

from domain.actions import ActionSchema, Lit, Param
from domain.errors import NoRoomError, WorldError
from domain.world.entities import InGripper
from domain.world.pose import Pose
from skills.checks import GRIPPER_AWAY, OBJECT_AT_LOCATION, PLACE_EMPTY, PLACE_WITHIN_REACH
from skills.context import SkillContext
from skills.failures import PlaceFailed, PlaceFailure
from skills.geometry import place_target
from skills.motion import RETREAT_LIFT, planned, retreat, tff
from skills.placement import sample_spot
from skills.primitives import Approach, StopReason
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill, Timing

PREPLACE = 0.08  # height of the pre-place pose above the place pose [m]
ARM_TIMEOUT = 20.0  # planned arm motion, planning + execution [s of simulated time]
CONTACT_FORCE = 8.0  # stop the descent on this contact force [N]
RETREAT_MARGIN = 0.03  # retreat this much further than the finger length [m]

_HOLDING = Lit("holding", ("robot", "object"), name="object in gripper")
_EFFECTS = (
    Lit("gripper_empty", ("robot",), name="gripper empty"),
    Lit("on", ("object", "surface"), name="object on the surface"),
    Lit("holding", ("robot", "object"), False, "object released"),
)
_BASE_PARAMS = (
    Param("robot", "robot"),
    Param("object", "item", "context", "the object in the gripper"),
    Param("surface", "surface", doc="a previously detected surface"),
)
_XY = (Param("x", "number", doc="[m] along the surface"), Param("y", "number", doc="[m] across"))


class Place(Skill):
    name = "place"
    figures = ("place_s", "place_platform_s")
    duration_params = ("robot", "surface")
    schemas = (
        ActionSchema(
            "place",
            "place",
            (*_BASE_PARAMS, Param("station", "station", "context", "where the robot stands"), *_XY),
            (
                Lit("robot_at", ("robot", "station"), name="robot at the surface's station"),
                Lit("surface_at", ("surface", "station"), name="surface known in world model"),
                Lit(
                    "may_place", ("robot", "surface"), name="surface not out of this robot's reach"
                ),
                _HOLDING,
            ),
            _EFFECTS,
        ),
        ActionSchema(
            "place_on_platform",
            "place",
            (*_BASE_PARAMS, *_XY),
            (
                Lit("carries", ("robot", "surface"), name="surface known in world model"),
                Lit("platform_free", ("surface",), name="room on the platform"),
                _HOLDING,
            ),
            (*_EFFECTS, Lit("platform_free", ("surface",), False, "platform taken")),
        ),
    )
    pre_checks = (PLACE_WITHIN_REACH, PLACE_EMPTY)
    post_checks = (OBJECT_AT_LOCATION, GRIPPER_AWAY)

    def duration_s(self, t: Timing) -> float:
        """The robot's measured mean ``place_s`` [s] onto a table, ``place_platform_s`` onto
        its platform (a surface the robot carries)."""
        return t.profile.durations.figure("place_platform_s" if t.on_platform() else "place_s")

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        surface = ctx.world.surface(ctx.world.surface_id(str(inputs["surface"])))
        held = ctx.world.held_by(ctx.robot)
        if held is None:
            raise WorldError(f"robot {ctx.robot!r} holds nothing to place")
        args: dict[str, Any] = {"robot": ctx.robot, "object": held.id, "surface": surface.id}
        if surface.carried_by is None:
            args["station"] = surface.station
        x, y = inputs.get("x"), inputs.get("y")
        if x is None or y is None:
            spot = sample_spot(ctx, surface.id, held)
            if spot is None:
                raise NoRoomError(ctx.robot, surface.id, held.id, surface.label)
            x, y = spot
        args["x"], args["y"] = float(x), float(y)
        schema = "place_on_platform" if surface.carried_by is not None else "place"
        return SkillCall.make(self.name, schema, args)

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        outcome = self._place(ctx, call)
        if not outcome.ok:
            self._safe(ctx, outcome)
        b = call.binding  # the camera turns to the spot: the object is observed where it lies
        ctx.primitives.look_at(ctx.world.surface_pose(b["surface"]) @ Pose((b["x"], b["y"], 0.0)))
        return outcome

    @staticmethod
    def _safe(ctx: SkillContext, outcome: StepOutcome) -> None:
        """After a failed place: while the gripper still holds the object, retreat holding it
        (up, then the transport posture); once it let go, finish releasing (open, detach) and
        retreat empty (up, then home). The object is then observed where it lies."""
        prims = ctx.primitives
        kind = outcome.failure.kind if isinstance(outcome.failure, PlaceFailed) else None
        holding = kind is not PlaceFailure.RETREAT_STOPPED and prims.gripper_state().holding
        if not holding:
            prims.open_gripper()
            prims.detach()
        lift = _LIFT.get(kind, RETREAT_LIFT) if kind is not None else RETREAT_LIFT
        retreat(prims, holding=holding, lift=lift)
        ctx.world.set_tool(ctx.robot, prims.tool_pose())

    def _place(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        prims, b = ctx.primitives, call.binding
        obj = ctx.world.object(b["object"])
        assert isinstance(obj.location, InGripper), "the precondition 'holding' was checked"
        grasp = obj.location.grasp
        target = place_target(ctx.world, b["surface"], obj, b["x"], b["y"])
        tool_target = target @ grasp.inverse()
        preplace = Pose(
            (*tool_target.position[:2], tool_target.position[2] + PREPLACE), tool_target.quat
        )
        down_to = Approach((0.0, 0.0, -1.0), PREPLACE)  # the descent, the links clear of all
        motion = planned(
            prims, lambda: prims.move_arm(preplace, timeout_s=ARM_TIMEOUT, then=down_to)
        )
        if not motion.ok:
            return _failed(PlaceFailure.NO_PREPLACE_MOTION, call, motion=motion)
        down = tff(prims, (0.0, 0.0, -1.0), "world", 0.03, PREPLACE + 0.04, CONTACT_FORCE)
        if down.stop not in (StopReason.CONTACT, StopReason.STALLED):
            return _failed(PlaceFailure.NO_CONTACT, call, moved_m=down.distance, stop=down.stop)
        prims.open_gripper()
        prims.detach()
        retreat = ctx.profile.finger_length + RETREAT_MARGIN
        away = tff(prims, (0.0, 0.0, -1.0), "tool", 0.05, retreat)
        ctx.world.set_tool(ctx.robot, prims.tool_pose())
        if away.distance < retreat * 0.9:
            return _failed(
                PlaceFailure.RETREAT_STOPPED, call, moved_m=away.distance, stop=away.stop
            )
        return StepOutcome()


_LIFT = {PlaceFailure.NO_PREPLACE_MOTION: 0.0, PlaceFailure.NO_CONTACT: PREPLACE}
"""[m] straight up before the retreat after a failure of these kinds (RETREAT_LIFT otherwise)."""


def _failed(kind: PlaceFailure, call: SkillCall, **fields: Any) -> StepOutcome:
    b = call.binding
    failure = PlaceFailed(kind, str(b["object"]), str(b["surface"]), b["x"], b["y"], **fields)
    return StepOutcome(failure)
