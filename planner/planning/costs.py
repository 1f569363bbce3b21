"""Estimated durations of skill calls: the action costs plans are made and scheduled with.

A drive takes the route estimate of :mod:`robots.sim.base.routes` (the legs navigation drives on
the map, timed with the driver's own speed and turning laws) plus the robot's measured extra
(mostly the arm's move into its transport posture: from where it worked when the drive leaves a
station, from its home or transport posture otherwise); a pick or place takes the robot's
measured median (``SkillDurations`` in robots/profiles.py, with the command that measured them). Costs in the
PDDL are integers in units of :data:`COST_UNIT`.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence

from domain.actions import ActionSchema
from domain.pddl.costs import add_action_costs
from domain.pddl.export import Export
from domain.predicates import OFF_STATION
from domain.world.entities import Obstacle
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import get_profile
from robots.sim.base import routes
from skills.floor import Rect
from skills.results import SkillCall

log = logging.getLogger(__name__)

COST_UNIT = 0.1  # [s] per PDDL cost unit
COST_PARAMS: dict[str, tuple[str, ...]] = {
    "drive_to_station": ("robot", "origin", "station"),
    "pick": ("robot",),
    "place": ("robot",),
}
"""The parameters each skill's duration depends on (the rest do not change it)."""
COSTED_ENGINES = frozenset({"fast-downward-opt"})
"""Engines that get action costs: cost-optimal search minimises the sum of durations. The
satisficing ones ignore costs (pyperplan has none; Fast Downward's lama-first searches with unit
costs), so ``auto`` weighs durations through the schedule instead (planning.makespan)."""
UNKNOWN_SKILL_S = 5.0  # [s] for a skill without a duration model (logged)


def duration_s(world: World, skill: str, binding: Mapping[str, object]) -> float:
    """Estimated simulated seconds of ``skill`` with ``binding`` (world ids) from ``world``."""
    robot = world.robot(str(binding["robot"]))
    prof = get_profile(robot.model)
    if skill == "drive_to_station":
        origin, station = str(binding["origin"]), str(binding["station"])
        if origin == station:
            return 0.0
        if station == OFF_STATION:  # a park: back out of the station to a spot just off it
            return prof.durations.leave_s + prof.durations.drive_extra_s
        if station not in world.stations:
            return 0.0
        goal = prof.skill.model.base_at(world.stations[station].pose)
        start = _start(world, robot.id, origin)
        extra = prof.durations.extra_s(from_station=origin in world.stations)
        return routes.estimate(world, prof, start, goal).time_s + extra
    if skill == "pick":
        return prof.durations.pick_s
    if skill == "place":
        return prof.durations.place_s
    log.warning("no duration model for skill %r; assuming %.0f s", skill, UNKNOWN_SKILL_S)
    return UNKNOWN_SKILL_S


def leave_s(world: World, robot_id: str) -> float:
    """Seconds [s] from the start of a drive until the robot is clear of the station it leaves."""
    return get_profile(world.robot(robot_id).model).durations.leave_s


def _start(world: World, robot_id: str, origin: str) -> Pose:
    robot = world.robot(robot_id)
    if origin == OFF_STATION or origin not in world.stations:
        return robot.pose
    return get_profile(robot.model).skill.model.base_at(world.stations[origin].pose)


def call_duration_s(world: World, call: SkillCall) -> float:
    return duration_s(world, call.skill, call.binding)


def plan_bindings(world: World, calls: Iterable[SkillCall]) -> list[dict[str, object]]:
    """The calls' bindings as steps of one plan from ``world``: a drive from a parking spot the
    robot parked at earlier in the plan (just off a station) has that station as its origin,
    not where the robot stood when the plan began."""
    parked: dict[str, str] = {}  # robot -> station it parked off
    out = []
    for c in calls:
        binding = dict(c.binding)
        robot = str(binding["robot"])
        if c.skill == "drive_to_station":
            origin, station = str(binding.get("origin")), str(binding.get("station"))
            if origin == OFF_STATION and robot in parked:
                binding["origin"] = parked[robot]
            parked.pop(robot, None)
            if station == OFF_STATION and origin in world.stations:
                parked[robot] = origin
        out.append(binding)
    return out


def plan_durations_s(world: World, calls: Iterable[SkillCall]) -> list[float]:
    """The calls' estimated durations [s] as steps of one plan from ``world``
    (:func:`plan_bindings`: a drive from a parking spot is estimated from that station's
    dock)."""
    calls = list(calls)
    return [
        duration_s(world, c.skill, b)
        for c, b in zip(calls, plan_bindings(world, calls), strict=True)
    ]


def drive_route(
    world: World, binding: Mapping[str, object], around: Sequence[Rect] = ()
) -> tuple[list[tuple[float, float]], float] | None:
    """A station-to-station drive's route on the layout (its corners [m]) and the time [s] the
    base moves on it (the drive's duration less the arm's extra), round the footprints
    ``around`` too (robots standing in the way, as navigation routes round them); None for other
    drives."""
    robot = world.robot(str(binding["robot"]))
    prof = get_profile(robot.model)
    origin, station = str(binding["origin"]), str(binding["station"])
    if origin == station or station not in world.stations:
        return None
    goal = prof.skill.model.base_at(world.stations[station].pose)
    start = _start(world, robot.id, origin)
    if around:
        world = world.copy()
        for k, r in enumerate(around):
            pose = Pose.from_xyz_yaw(r.x, r.y, 0.0, r.yaw)
            size = (2 * r.hx, 2 * r.hy, 1.0)
            world.add_obstacle(Obstacle(f"~{r.name}~{k}", r.name, size, pose))
    points = routes.route_points(world, prof, start, goal)
    return points, routes.estimate(world, prof, start, goal).time_s


def dock_pose(world: World, robot_id: str, station: str) -> Pose:
    """Where ``robot_id``'s base stands docked at ``station`` (its pose at no station)."""
    return _start(world, robot_id, station)


def total_s(world: World, calls: Iterable[SkillCall]) -> float:
    """The sum of the calls' estimated durations [s] (the plan's cost)."""
    return sum(plan_durations_s(world, calls))


def add_costs(export: Export, world: World) -> None:
    """Action costs [COST_UNIT] on ``export``'s problem, from ``world``'s layout and robots."""

    def params(schema: ActionSchema) -> tuple[str, ...]:
        names = {p.name for p in schema.entity_params}
        return tuple(n for n in COST_PARAMS.get(schema.skill, ("robot",)) if n in names)

    longest: dict[str, float] = {}

    def cost(schema: ActionSchema, binding: Mapping[str, str]) -> int:
        seconds = duration_s(world, schema.skill, binding)
        if schema.skill == "drive_to_station" and binding.get("station") == OFF_STATION:
            robot = str(binding["robot"])
            if robot not in longest:
                longest[robot] = _longest_drive_s(world, robot)
            seconds += longest[robot]
        return round(seconds / COST_UNIT)

    add_action_costs(export, params, cost)


def _longest_drive_s(world: World, robot: str) -> float:
    """The longest station-to-station drive of ``robot`` [s]: what a park costs on top of its
    duration in the cost-optimal search, so that a plan parks only to make way (the static costs
    cannot place the parking spot, so the drive on from it is estimated from the start pose)."""
    stations = sorted(world.stations)
    drives = [
        duration_s(world, "drive_to_station", {"robot": robot, "origin": a, "station": b})
        for a in stations
        for b in stations
    ]
    return max(drives, default=0.0)
