"""drive_to_station: station known in the world model -> robot at station."""

from __future__ import annotations

from typing import Any

from domain.actions import ActionSchema, Lit, Param
from domain.pose import Pose
from domain.predicates import OFF_STATION
from skills.context import SkillContext
from skills.motion import planned
from skills.parking import park
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill

BACK_OFF = 0.25  # [m] backwards before folding the arm when the fold would touch the table

_PARAMS = (
    Param("robot", "robot"),
    Param("station", "station", doc="the station to drive to"),
    Param("origin", "station", "context", "where the robot stands now"),
)
_AT = Lit("robot_at", ("robot", "station"), name="robot at station")
_LEAVES = Lit("robot_at", ("robot", "origin"), False, "robot left its origin")
_FROM = Lit("robot_at", ("robot", "origin"), name="robot at its origin")
_KNOWN = Lit("station_known", ("station",), name="station known in world model")
_FREE = Lit("station_free", ("station",), name="no other robot at the station")
_TAKES = Lit("station_free", ("station",), False, "station taken")
_FREES = Lit("station_free", ("origin",), name="origin free again")


class DriveToStation(Skill):
    """Drive to a station; or, with ``station = off_station``, park: leave the station for a free
    spot of the floor (out of the way of the other robots' approaches)."""

    name = "drive_to_station"
    schemas = (
        ActionSchema(
            "drive_to_station",
            "drive_to_station",
            _PARAMS,
            (
                _KNOWN,
                _FROM,
                _FREE,
                Lit("drives_empty_only", ("robot",), name="robot drives empty-handed"),
                Lit("gripper_empty", ("robot",), name="gripper empty before driving"),
            ),
            (_AT, _LEAVES, _TAKES, _FREES),
            chain=("origin", "station"),
        ),
        ActionSchema(
            "drive_to_station_holding",
            "drive_to_station",
            _PARAMS,
            (
                _KNOWN,
                _FROM,
                _FREE,
                Lit("drives_holding", ("robot",), name="robot may drive holding"),
            ),
            (_AT, _LEAVES, _TAKES, _FREES),
            chain=("origin", "station"),
        ),
        ActionSchema(
            "park",
            "drive_to_station",
            _PARAMS,
            (
                Lit("parking", ("station",), name="a parking place (off every station)"),
                _FROM,
                Lit("station_known", ("origin",), name="robot at a station"),
                Lit("gripper_empty", ("robot",), name="gripper empty before driving"),
            ),
            (_AT, _LEAVES, _FREES),
        ),
    )

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        name = str(inputs["station"])
        station = OFF_STATION if name == OFF_STATION else ctx.world.station_id(name)
        robot = ctx.world.robot(ctx.robot)
        origin = robot.station or OFF_STATION
        holding = robot.capabilities.may_drive_holding
        schema = "drive_to_station_holding" if holding else "drive_to_station"
        if station == OFF_STATION:
            schema = "park"
        return SkillCall.make(
            self.name, schema, {"robot": ctx.robot, "station": station, "origin": origin}
        )

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        prims = ctx.primitives
        posture = planned(prims, lambda: prims.move_arm_posture("transport", timeout_s=20.0))
        if not posture.ok and "collision" in posture.detail:
            # the posture touches the table in front: back off a little, then fold the arm
            prims.navigate(prims.base_pose() @ Pose((-BACK_OFF, 0.0, 0.0)))
            posture = planned(prims, lambda: prims.move_arm_posture("transport", timeout_s=20.0))
        if not posture.ok:
            return StepOutcome("arm to transport pose", f"{posture.status.value}: {posture.detail}")
        if call.binding["station"] == OFF_STATION:
            return park(ctx)
        goal = ctx.profile.model.base_at(ctx.world.station(call.binding["station"]).pose)
        nav = prims.navigate(goal)
        if not nav.ok:
            return StepOutcome("navigate to station", f"{nav.status.value}: {nav.detail}")
        return StepOutcome()
