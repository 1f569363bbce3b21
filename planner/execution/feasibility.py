"""Geometry before planning: which robot can pick which object, and place on which surface.

Before each plan, every pick (an object on a station's table) and every place (a station's
table) is checked for every acting robot, from the pose the robot docks to at that station:
first what the robot model alone rules out (an object heavier than its payload, or with no
grasp its gripper opens wide enough for), then the reach shell of the robot profile (shoulder distance within ``reach_min .. reach_max``),
then, when the backend can tell (the sim backend's ``sight``), whether the robot's camera can be
turned to see the object from there (the pick redetects it before it moves), then, when the
backend can solve IK (the sim backend's ``reach_ik``), the arm's IK for the grasp
poses of the object (any top or side grasp, with the pick's own pregrasp, collision-free with the
object itself as the pick's motion must be) or for a few free spots of the surface. The base is
taken ``DOCK_SLACK`` behind its docking pose: the pick runs from where the base really stopped
and on the object's detected pose, and the check must not accept what only the ideal pose
reaches. Infeasible pairs become planner facts: ``may_reach(robot, object)`` and
``may_place(robot, surface)`` are false for them, so the plan gives the work to a robot that can
do it. With the physics (``ik`` given) a robot must also be able to drive to the station on the
floor (skills.floor: a way for a robot of its size from where it stands into the station's
approach). An object or a goal surface that no acting robot can serve is reported before anything
moves, e.g. "part 3: out of reach of pr2_1 (0.93 m high, 0.43 m deep) and little_helper_2 (no
IK)". Verdicts are cached by robot and target (a pick's by the object's pose, kept for a
re-detection within detection noise of it), so a replan pays only for what moved; the cache
(:class:`Verdicts`) is shared by the checks of one world. :mod:`planner.execution.geometry`
makes the check that ``plan``, every plan of a run and the console use, its probes on the
scenario's kinematic scene.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from domain.goals.goal import Goal, options_of
from domain.world.entities import OnSurface, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from skills import floor, grasps
from skills.parking import footprint
from skills.profile import RobotProfile

log = logging.getLogger(__name__)

IKProbe = Callable[[str, Pose, Sequence[Pose], Collection[str]], bool]
"""(robot id, base pose, tool targets, objects the fingers may touch) -> whether the arm
reaches every target from that base, the first one without other collisions."""
SightProbe = Callable[[str, Pose, Pose], bool]
"""(robot id, base pose, object pose) -> whether the robot, its base there, can turn a camera
to have the object in view (the pick redetects it from its dock)."""

SPOTS = 3  # free spots of a surface tried with IK
ABOVE = 0.1  # tool target over a spot: the grasp of a mid-sized object resting there [m]
PREPLACE = 0.2  # the pre-place tool target over a spot: a tall object, plus the approach [m]
SAME_POSE_M, SAME_POSE_RAD = 0.005, 0.035  # an object re-detected within these of a checked
# pose (5 mm, 2 deg: detection noise) keeps that pose's verdict
DOCK_SLACK = 0.01  # [m] a docked base stops within ~5 mm (navigation settles to a quarter of
# its 2 cm tolerance) and detections err by ~3 mm: reach is checked from this far further back


@dataclass(frozen=True)
class Verdict:
    robot: str
    target: str  # an object id (pick) or a surface id (place)
    ok: bool
    why: str = ""  # e.g. "0.93 m high, 0.43 m deep" or "no IK"


@dataclass
class Verdicts:
    """The verdicts of checks on one world, by robot and target; shareable by every check of
    that world (``lock`` held while a check reads or fills it)."""

    lock: threading.RLock = field(default_factory=threading.RLock)
    picks: dict[tuple[str, str], list[tuple[Pose, Verdict]]] = field(default_factory=dict)
    places: dict[tuple[str, str], Verdict] = field(default_factory=dict)
    regions: dict[float, floor.Regions] = field(default_factory=dict)  # floors, by drive radius


@dataclass
class Feasibility:
    """Checks picks and places before planning; fills the world's planner facts.

    sync: called with the world before each check (the kinematic scene of
    :mod:`planner.execution.geometry` moves its objects there); cache: the verdicts, shared
    with other checks of the same world; ruled_out: what the last :meth:`apply` ruled out for
    the acting robots."""

    profiles: Mapping[str, RobotProfile]  # by model name
    ik: IKProbe | None = None
    sight: SightProbe | None = None
    sync: Callable[[World], None] | None = None
    cache: Verdicts = field(default_factory=Verdicts)
    calls: int = 0  # checks done (cache misses)
    seconds: float = 0.0  # time spent in them [s]
    ruled_out: tuple[Verdict, ...] = ()
    _marks: dict[str, set[tuple[str, str]]] = field(default_factory=dict)

    @property
    def geometric(self) -> bool:
        """Whether the check asks the robots' geometry (IK), not only the models' numbers."""
        return self.ik is not None

    def apply(self, world: World, robots: Sequence[str], goal: Goal | None = None) -> list[str]:
        """Set ``world.out_of_reach`` / ``world.cannot_place`` from the checks; the messages
        for goal objects and goal surfaces that no acting robot can serve."""
        with self.cache.lock:
            if self.sync is not None:
                self.sync(world)
            picks = [self.pick(world, r, o) for o in _table_objects(world) for r in robots]
            places = [self.place(world, r, s) for s in _tables(world) for r in robots]
        self.ruled_out = tuple(v for v in (*picks, *places) if not v.ok)
        world.out_of_reach = self._mark(world.out_of_reach, picks, "pick")
        world.cannot_place = self._mark(world.cannot_place, places, "place")
        wanted = _goal_ids(goal) if goal is not None else None
        out = []
        for verdicts in (picks, places):
            for target in sorted({v.target for v in verdicts}):
                mine = [v for v in verdicts if v.target == target]
                if all(not v.ok for v in mine) and (wanted is None or target in wanted):
                    out.append(_message(world, target, mine))
        return out

    def _mark(
        self, facts: set[tuple[str, str]], verdicts: list[Verdict], kind: str
    ) -> set[tuple[str, str]]:
        """``facts`` with this check's earlier marks replaced by the new ones (what the executor
        learned at run time stays)."""
        learned = facts - self._marks.get(kind, set())
        new = {(v.robot, v.target) for v in verdicts if not v.ok}
        self._marks[kind] = new - learned
        return learned | new

    # picks -------------------------------------------------------------------------------------
    def pick(self, world: World, robot: str, object_id: str) -> Verdict:
        obj = world.object(object_id)
        pose = world.object_pose(object_id)
        seen = self.cache.picks.setdefault((robot, object_id), [])
        for checked, verdict in seen:
            if checked.distance(pose) <= SAME_POSE_M and checked.angle_to(pose) <= SAME_POSE_RAD:
                return verdict
        verdict = self._timed(lambda: self._pick(world, robot, obj, pose))
        seen.append((pose, verdict))
        return verdict

    def _pick(self, world: World, robot: str, obj: WorldObject, pose: Pose) -> Verdict:
        profile, station, base = self._docked(world, robot, obj.location.surface)  # type: ignore[union-attr]
        unfit = _unfit(profile, obj)
        if unfit:
            return Verdict(robot, obj.id, False, unfit)
        no_way = self._no_way(world, robot, obj.location.surface)  # type: ignore[union-attr]
        if no_way:
            return Verdict(robot, obj.id, False, no_way)
        point = (float(pose.t[0]), float(pose.t[1]), float(pose.t[2]))
        if not profile.within_reach(base, point):  # the pick's own precondition
            return Verdict(robot, obj.id, False, _where(station, pose))
        if self.sight is not None and not self.sight(robot, base, pose):
            return Verdict(robot, obj.id, False, "out of its camera's view")
        if self.ik is None:
            return Verdict(robot, obj.id, True)
        for g in grasps.candidates(obj, profile.gripper_max_width, profile.finger_length):
            grasp = pose @ g.tool_in_object
            if self.ik(robot, base, (grasps.pregrasp(grasp, grasps.approach(g)), grasp), ()):
                return Verdict(robot, obj.id, True)
        return Verdict(robot, obj.id, False, "no IK")

    def _docked(self, world: World, robot: str, surface_id: str) -> tuple[RobotProfile, Pose, Pose]:
        """The robot's profile, the surface's station pose and the base docked there (less the
        docking slack)."""
        profile = self.profiles[world.robot(robot).model]
        station = world.station(str(world.surface(surface_id).station)).pose
        return profile, station, profile.model.base_at(station) @ Pose((-DOCK_SLACK, 0.0, 0.0))

    def _no_way(self, world: World, robot: str, surface_id: str) -> str:
        """Why the robot cannot drive to the surface's station on the floor ("" when it can, or
        stands there): no way in to the station from where it can turn, for a robot of its size
        (skills.floor). Checked with the physics backends only (``ik`` given): there the floor
        is a real one."""
        station = str(world.surface(surface_id).station)
        r = world.robot(robot)
        if self.ik is None or r.station == station:
            return ""
        profile = self.profiles[r.model]
        radius = profile.drive_radius
        if radius not in self.cache.regions:
            self.cache.regions[radius] = floor.regions(floor.world_map(world), radius)
        regions, static = self.cache.regions[radius], floor.world_map(world)
        half = footprint(profile)[1] / 2
        here = floor.way_out(static, regions, r.pose, half)
        there = floor.way_in(static, regions, world.station(station).pose, half)
        if here and there and regions.at(here[0]) == regions.at(there[0]):
            return ""
        return f"no way to drive to {world.station(station).label}"

    # places ------------------------------------------------------------------------------------
    def place(self, world: World, robot: str, surface_id: str) -> Verdict:
        key = (robot, surface_id)
        if key not in self.cache.places:
            self.cache.places[key] = self._timed(lambda: self._place(world, robot, surface_id))
        return self.cache.places[key]

    def _place(self, world: World, robot: str, surface_id: str) -> Verdict:
        s = world.surface(surface_id)
        profile, station, base = self._docked(world, robot, surface_id)
        no_way = self._no_way(world, robot, surface_id)
        if no_way:
            return Verdict(robot, surface_id, False, no_way)
        points = _spots(s)
        shoulder = np.array(profile.shoulder(base))
        dist = np.linalg.norm(points - shoulder, axis=1)
        inside = (dist >= profile.reach_min) & (dist <= profile.reach_max)
        if not inside.any():
            k = int(np.argmin(np.abs(dist - (profile.reach_min + profile.reach_max) / 2)))
            return Verdict(robot, surface_id, False, _where(station, Pose(tuple(points[k]))))
        if self.ik is None:
            return Verdict(robot, surface_id, True)
        mid = (profile.reach_min + profile.reach_max) / 2
        order = np.argsort(np.where(inside, np.abs(dist - mid), np.inf))[:SPOTS]
        down = Pose.from_rotation(np.diag([1.0, -1.0, -1.0]), (0.0, 0.0, 0.0))  # tool z down
        near = [o.id for o in world.objects_on(surface_id)]  # the sampler keeps clear of them
        for k in order:
            spot = Pose(tuple(points[k])) @ down
            preplace = Pose((0.0, 0.0, PREPLACE - ABOVE)) @ spot  # higher up, tool still down
            if inside[k] and self.ik(robot, base, (preplace, spot), near):
                return Verdict(robot, surface_id, True)
        return Verdict(robot, surface_id, False, "no IK")

    def _timed(self, fn: Callable[[], Verdict]) -> Verdict:
        t0 = time.perf_counter()
        try:
            return fn()
        finally:
            self.calls += 1
            self.seconds += time.perf_counter() - t0


def _unfit(profile: RobotProfile, obj: WorldObject) -> str:
    """Why the robot model cannot hold ``obj`` at all, from the model alone ("" if it can): too
    heavy for its payload, or no grasp that its gripper opens wide enough for."""
    payload = profile.model.payload
    if payload is not None and not profile.model.lifts(obj.mass):
        return payload.why(obj.mass)
    if not grasps.candidates(obj, profile.gripper_max_width, profile.finger_length):
        size = " x ".join(f"{100 * d:.0f}" for d in obj.size)
        return f"{size} cm, wider than its gripper opens ({100 * profile.gripper_max_width:.0f} cm)"
    return ""


def _where(station: Pose, target: Pose) -> str:
    """How high [m] above the floor and how deep [m] beyond the station point a target is."""
    local = station.inverse() @ target
    return f"{target.position[2]:.2f} m high, {local.position[0]:.2f} m deep"


def _spots(s: Surface, step: float = 0.1, edge: float = 0.08) -> np.ndarray:
    """(N, 3) tool targets ``ABOVE`` a surface's top, on a grid (world frame)."""
    xs = np.arange(edge, max(edge, s.size[0] - edge) + 1e-9, step)
    ys = np.arange(edge, max(edge, s.size[1] - edge) + 1e-9, step)
    xy = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    local = np.column_stack([xy, np.full(len(xy), ABOVE)])
    return local @ s.origin.rotation.T + s.origin.t


def _table_objects(world: World) -> list[str]:
    out = []
    for o in world.objects.values():
        if isinstance(o.location, OnSurface) and world.surface(o.location.surface).station:
            out.append(o.id)
    return sorted(out)


def _tables(world: World) -> list[str]:
    return sorted(s.id for s in world.surfaces.values() if s.station is not None)


def _goal_ids(goal: Goal) -> set[str]:
    return {arg for clause in goal.clauses for atom in options_of(clause) for arg in atom.args}


def _message(world: World, target: str, verdicts: list[Verdict]) -> str:
    label = world.objects[target].label if target in world.objects else world.surface(target).label
    what = "out of reach of" if target in world.objects else "no reachable spot for"
    robots = " and ".join(f"{v.robot} ({v.why})" for v in verdicts)
    return f"{label}: {what} {robots}"
