"""drive_to_station: station known in the world model -> robot at station."""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from domain.actions import ActionSchema, Lit, Param
from domain.predicates import OFF_STATION
from domain.world.model import World
from domain.world.pose import Pose
from skills.context import SkillContext
from skills.failures import DriveFailed, DriveFailure
from skills.motion import planned
from skills.parking import park, parking_poses
from skills.primitives import NavStatus
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill, Timing

log = logging.getLogger(__name__)
SPOTS = 8  # parking spots near the station looked at for waiting
ENTRY = 1.0  # [m] behind the dock: where the spots to wait at are looked for nearest first
OFF_WAY = 1.5  # [m] from another robot's way out, at least, where one can
WAIT_TICK_S = 0.1  # [s] a staged drive checks its guard this often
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
    spot of the floor (out of the way of the other robots' approaches).

    Staged (the executor gives it a guard: another robot still holds the station and is about
    to leave it): drive to a free spot near the station first (a parking spot that keeps the
    other robot's way out), wait there until the station is free, then drive in."""

    name = "drive_to_station"
    guards = (_FREE.label,)
    figures = ("drive_extra_s", "start_extra_s", "leave_s")
    duration_params = ("robot", "origin", "station")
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
        if not posture.ok and posture.collision is not None:
            # the posture touches the table in front: back off a little, then fold the arm
            prims.navigate(prims.base_pose() @ Pose((-BACK_OFF, 0.0, 0.0)))
            posture = planned(prims, lambda: prims.move_arm_posture("transport", timeout_s=20.0))
        robot, station = ctx.robot, str(call.binding["station"])
        if not posture.ok:
            return StepOutcome(DriveFailed(DriveFailure.ARM_NOT_STOWED, robot, station, posture))
        if station == OFF_STATION:
            return park(ctx)
        goal = ctx.profile.model.base_at(ctx.world.station(call.binding["station"]).pose)
        if ctx.guard is not None:
            waited = _stage(ctx, goal, station)
            if not waited.ok:
                return waited
            if not _FREE.ground(call.binding).holds(ctx.world):
                return StepOutcome(DriveFailed(DriveFailure.STATION_TAKEN, robot, station))
        nav = prims.navigate(goal)
        if not nav.ok:
            return StepOutcome(DriveFailed.of_nav(robot, station, nav))
        return StepOutcome()

    def undone_by_others(self, ctx: SkillContext, lit: Lit, binding: Mapping[str, Any]) -> bool:
        """The origin is no longer free because another robot drove in after this one left."""
        return lit == _FREES and ctx.world.robot(ctx.robot).station != binding["origin"]

    def duration_s(self, t: Timing) -> float:
        """The route model's time [s] from the origin's dock (the robot's pose off any station)
        to the station's, plus ``drive_extra_s`` from a station or ``start_extra_s`` from off
        any (the arm into transport); a park (to ``off_station``) takes ``leave_s`` plus
        ``drive_extra_s``; 0 to where the robot is already or to a station not in the world."""
        figures = t.profile.durations
        origin, station = str(t.binding["origin"]), str(t.binding["station"])
        if origin != station and station == OFF_STATION:
            return figures.leave_s + figures.drive_extra_s
        ends = self.base_route(t.binding, t.profile, t.world)
        if ends is None:
            return 0.0
        extra = figures.extra_s(from_station=origin in t.world.stations)
        return t.routes.drive_s(t.world, str(t.binding["robot"]), *ends) + extra

    def cost_s(self, t: Timing) -> float:
        """A park costs the robot's longest station-to-station drive on top of its duration,
        so that a cost-optimal plan parks only to make way (static costs cannot place the
        parking spot, so the drive on from it is estimated from the robot's start pose)."""
        seconds = self.duration_s(t)
        if t.binding.get("station") != OFF_STATION or t.binding.get("origin") == OFF_STATION:
            return seconds
        robot, stations = str(t.binding["robot"]), sorted(t.world.stations)
        drives = [
            self.duration_s(replace(t, binding={"robot": robot, "origin": a, "station": b}))
            for a in stations
            for b in stations
        ]
        return seconds + max(drives, default=0.0)

    def plan_binding(
        self, binding: Mapping[str, object], world: World, memo: dict[str, str]
    ) -> dict[str, object]:
        """A drive from a parking spot the robot parked at earlier in the plan (just off a
        station) has that station as its origin, not where the robot stood when the plan
        began (``memo``: robot -> the station it parked off)."""
        out = dict(binding)
        robot = str(out["robot"])
        origin, station = str(out.get("origin")), str(out.get("station"))
        if origin == OFF_STATION and robot in memo:
            out["origin"] = memo[robot]
        memo.pop(robot, None)
        if station == OFF_STATION and origin in world.stations:
            memo[robot] = origin
        return out

    def base_route(
        self, binding: Mapping[str, object], profile: RobotProfile, world: World
    ) -> tuple[Pose, Pose] | None:
        """From the origin's dock (the robot's pose when the origin is no station) to the
        station's dock; None to where the robot already is or to no station (a park)."""
        origin, station = str(binding["origin"]), str(binding["station"])
        if origin == station or station not in world.stations:
            return None
        goal = profile.model.base_at(world.stations[station].pose)
        return dock_pose(world, profile, str(binding["robot"]), origin), goal


def dock_pose(world: World, profile: RobotProfile, robot: str, station: str) -> Pose:
    """Where the base of ``robot`` (with ``profile``) stands docked at ``station``; its pose
    in ``world`` when ``station`` is none (off every station)."""
    if station == OFF_STATION or station not in world.stations:
        return world.robot(robot).pose
    return profile.model.base_at(world.stations[station].pose)


def waiting_spots(
    ctx: SkillContext, dock: Pose, ways: tuple[tuple[tuple[float, float], tuple[float, float]], ...]
) -> list[Pose]:
    """Free parking spots near the way in (``ENTRY`` behind the dock: on the side the robot
    drives in from, not across the table from it), those off the other robots' ways out first
    (``ways``: the segments of their routes, ``OFF_WAY`` wide on each side)."""
    entry = dock @ Pose((-ENTRY, 0.0, 0.0))
    spots = parking_poses(ctx.world, ctx.robot, ctx.backend.profiles, near=entry, tries=SPOTS)
    gap = [min((_to_segment(p.t[:2], a, b) for a, b in ways), default=math.inf) for p in spots]
    ranked = sorted(range(len(spots)), key=lambda k: (gap[k] < OFF_WAY, k))
    return [spots[k] for k in ranked][:3]


def _to_segment(p: Any, a: tuple[float, float], b: tuple[float, float]) -> float:
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / max(dx * dx + dy * dy, 1e-9)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def _stage(ctx: SkillContext, dock: Pose, station: str) -> StepOutcome:
    """Wait for the guard near the station (see :class:`DriveToStation`)."""
    guard, prims = ctx.guard, ctx.primitives
    assert guard is not None
    state, waited = guard.released(), 0.0
    if state is False:
        for spot in waiting_spots(ctx, dock, guard.ways_out):
            log.debug("%s waits at (%.2f, %.2f) for the station", ctx.robot, *spot.t[:2])
            nav = prims.navigate(spot, until=lambda: guard.released() is not False)
            if nav.ok or nav.status is NavStatus.STOPPED:
                break  # there, or released on the way; else the next spot (none: stay)
        while (state := guard.released()) is False and waited < guard.timeout_s:
            prims.idle(WAIT_TICK_S)
            waited += WAIT_TICK_S
    log.debug(
        "%s released after %.1f s of waiting (t = %.1f s)",
        ctx.robot,
        waited,
        ctx.backend.sim_time(),
    )
    if state is not True:
        kind = DriveFailure.HOLDER_STAYED if state is None else DriveFailure.STILL_HELD
        return StepOutcome(DriveFailed(kind, ctx.robot, station, waited_s=waited))
    return StepOutcome()
