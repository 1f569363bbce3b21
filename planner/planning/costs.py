"""Estimated durations of skill calls: the action costs plans are made and scheduled with.

Each skill declares its own duration model (``Skill.duration_s`` on the measured figures it
names, :mod:`skills.durations`); this module only looks the skills up in the library and hands
them the robot's profile, the world and the route model the caller gave (planning never builds
one: the executor, session, CLI, console and benchmarks hand in
``robots.sim.base.routes.MapRoutes``). Costs in the PDDL are integers in units of
:data:`COST_UNIT`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar

from domain.actions import ActionSchema
from domain.errors import SkillplanError
from domain.pddl.costs import add_action_costs
from domain.pddl.export import Export
from domain.world.entities import Obstacle
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import PROFILES
from skills.drive import dock_pose as _dock_pose
from skills.durations import RouteModel
from skills.floor import Rect
from skills.library import SKILLS
from skills.profile import RobotProfile
from skills.results import SkillCall
from skills.skill import Skill, Timing

COST_UNIT = 0.1  # [s] per PDDL cost unit
COSTED_ENGINES = frozenset({"fast-downward-opt"})
"""Engines that get action costs: cost-optimal search minimises the sum of durations. The
satisficing ones ignore costs (pyperplan has none; Fast Downward's lama-first searches with unit
costs), so ``auto`` weighs durations through the schedule instead (planning.makespan)."""
Route = tuple[list[tuple[float, float]], float]  # (corners [m], seconds [s] the base moves)


class Durations:
    """Durations [s] of skill calls from ``world``: each skill's own model (``skills``, the
    library by default) with the robot's profile (``profiles`` by model name, the robot
    profiles by default) and the route model ``routes``."""

    def __init__(
        self,
        world: World,
        routes: RouteModel,
        profiles: Mapping[str, RobotProfile] | None = None,
        skills: Mapping[str, Skill] = SKILLS,
    ) -> None:
        self.world, self.routes, self.skills = world, routes, skills
        self.profiles = profiles or {name: p.skill for name, p in PROFILES.items()}

    def profile(self, robot: str) -> RobotProfile:
        """The skill-facing profile of ``robot`` (a world id)."""
        return self.profiles[self.world.robot(robot).model]

    def skill(self, name: str) -> Skill:
        if name not in self.skills:
            raise SkillplanError(f"no skill {name!r}; known skills: {', '.join(self.skills)}")
        return self.skills[name]

    def of(self, skill: str, binding: Mapping[str, object]) -> float:
        """Estimated simulated seconds [s] of ``skill`` with ``binding`` (world ids)."""
        prof = self.profile(str(binding["robot"]))
        return self.skill(skill).duration_s(Timing(binding, prof, self.world, self.routes))

    def cost_s(self, skill: str, binding: Mapping[str, object]) -> float:
        """What the call costs a cost-optimal search [s] (``Skill.cost_s``)."""
        prof = self.profile(str(binding["robot"]))
        return self.skill(skill).cost_s(Timing(binding, prof, self.world, self.routes))

    def leave_s(self, robot: str) -> float:
        """Seconds [s] from the start of a drive until ``robot`` is clear of the station it
        leaves (its measured ``leave_s``)."""
        return self.profile(robot).durations.leave_s

    def bindings(self, calls: Iterable[SkillCall]) -> list[dict[str, object]]:
        """The calls' bindings as steps of one plan from the world (``Skill.plan_binding``: a
        drive from a parking spot has the station it parked off as its origin)."""
        memo: dict[str, dict[str, str]] = {}
        return [
            self.skill(c.skill).plan_binding(c.binding, self.world, memo.setdefault(c.skill, {}))
            for c in calls
        ]

    def plan_s(self, calls: Iterable[SkillCall]) -> list[float]:
        """The calls' estimated durations [s] as steps of one plan from the world."""
        calls = list(calls)
        return [self.of(c.skill, b) for c, b in zip(calls, self.bindings(calls), strict=True)]

    def total_s(self, calls: Iterable[SkillCall]) -> float:
        """The sum of the calls' estimated durations [s] (the plan's cost)."""
        return sum(self.plan_s(calls))

    def route(
        self, skill: str, binding: Mapping[str, object], around: Sequence[Rect] = ()
    ) -> Route | None:
        """The route of a call whose base drives from one station to another (its corners
        [m]) and the seconds [s] the base moves on it, round the footprints ``around`` too
        (robots standing in the way, as navigation routes round them); None for other calls."""
        robot = str(binding["robot"])
        ends = self.skill(skill).base_route(binding, self.profile(robot), self.world)
        if ends is None:
            return None
        world = self.world
        if around:
            world = world.copy()
            for k, r in enumerate(around):
                pose = Pose.from_xyz_yaw(r.x, r.y, 0.0, r.yaw)
                world.add_obstacle(
                    Obstacle(f"~{r.name}~{k}", r.name, (2 * r.hx, 2 * r.hy, 1.0), pose)
                )
        return self.routes.points(world, robot, *ends), self.routes.drive_s(world, robot, *ends)

    def dock_pose(self, robot: str, station: str) -> Pose:
        """Where ``robot``'s base stands docked at ``station`` (its pose at no station)."""
        return _dock_pose(self.world, self.profile(robot), robot, station)

    def add_costs(self, export: Export) -> None:
        """Action costs [COST_UNIT] on ``export``'s problem (``Skill.cost_s`` of each grounded
        action, once per value of the parameters its duration depends on)."""

        def params(schema: ActionSchema) -> tuple[str, ...]:
            names = {p.name for p in schema.entity_params}
            return tuple(n for n in self.skill(schema.skill).duration_params if n in names)

        def cost(schema: ActionSchema, binding: Mapping[str, str]) -> int:
            return round(self.cost_s(schema.skill, binding) / COST_UNIT)

        add_action_costs(export, params, cost)


# The route model of the plan being made, for the modules that take only a world (the ones the
# CP-SAT model replaces): set by :func:`using` at planning's entries (planning.plan, schedule).
_ROUTES: ContextVar[RouteModel | None] = ContextVar("routes", default=None)


@contextmanager
def using(routes: RouteModel) -> Iterator[None]:
    """Within the block, :func:`of` and the functions below time drives with ``routes``."""
    token = _ROUTES.set(routes)
    try:
        yield
    finally:
        _ROUTES.reset(token)


class _NoRoutes:
    """The route model when none was handed in: timing a drive raises SkillplanError."""

    def _fail(self) -> SkillplanError:
        return SkillplanError(
            "no route model handed to planning: pass routes= (robots.sim.base.routes.MapRoutes "
            "for the map navigation drives on) to planner.planning.plan, or time the schedule "
            "within planner.planning.costs.using(routes)"
        )

    def drive_s(self, world: World, robot: str, start: Pose, goal: Pose) -> float:
        raise self._fail()

    def points(
        self, world: World, robot: str, start: Pose, goal: Pose
    ) -> list[tuple[float, float]]:
        raise self._fail()


def of(world: World) -> Durations:
    """The durations from ``world`` with the route model set by :func:`using` (none set: timing
    a drive raises SkillplanError)."""
    return Durations(world, _ROUTES.get() or _NoRoutes())


def duration_s(world: World, skill: str, binding: Mapping[str, object]) -> float:
    """:meth:`Durations.of` from ``world`` (see :func:`of`)."""
    return of(world).of(skill, binding)


def leave_s(world: World, robot_id: str) -> float:
    """:meth:`Durations.leave_s` from ``world``."""
    return of(world).leave_s(robot_id)


def plan_bindings(world: World, calls: Iterable[SkillCall]) -> list[dict[str, object]]:
    """:meth:`Durations.bindings` from ``world``."""
    return of(world).bindings(calls)


def plan_durations_s(world: World, calls: Iterable[SkillCall]) -> list[float]:
    """:meth:`Durations.plan_s` from ``world``."""
    return of(world).plan_s(calls)


def total_s(world: World, calls: Iterable[SkillCall]) -> float:
    """:meth:`Durations.total_s` from ``world``."""
    return of(world).total_s(calls)


def drive_route(
    world: World, binding: Mapping[str, object], around: Sequence[Rect] = ()
) -> Route | None:
    """:meth:`Durations.route` of a drive (a binding with an origin and a station)."""
    durations = of(world)
    driving = [n for n, s in durations.skills.items() if type(s).base_route is not Skill.base_route]
    for name in driving:
        found = durations.route(name, binding, around)
        if found is not None:
            return found
    return None


def dock_pose(world: World, robot_id: str, station: str) -> Pose:
    """:meth:`Durations.dock_pose` in ``world`` (no route model needed)."""
    robot = world.robot(robot_id)
    return _dock_pose(world, PROFILES[robot.model].skill, robot_id, station)


def add_costs(export: Export, world: World) -> None:
    """:meth:`Durations.add_costs` from ``world``."""
    of(world).add_costs(export)
