"""What stands on the floor, for navigation: the static map and the things not on it.

The static map is the world's tables and obstacles. Other robots (their footprints, at their
simulated poses) and objects lying on the floor (simulated poses) are *unmapped*: they are added
to the map when a route is planned, and watched while driving (a robot or object that moves into
the way makes navigation report BLOCKED). A robot that is navigating announces its goal
(:func:`heading_for`); routes of the others are planned around that goal's footprint too, where it
will stand (not watched while driving: it is not there yet).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TypeVar

import numpy as np

from domain.world.pose import Pose
from robots.sim.world.scene import Scene
from skills.floor import FloorMap, Rect, footprint_points, static_rects

T = TypeVar("T")
FLOOR_OBJECT_Z = 0.4  # an object whose centre is lower than this [m] lies on the floor
MOVING = 0.05  # [m/s] a robot slower than this is standing (its footprint is watched as is)
BESIDE_GOAL_M = 0.3  # [m] a robot this near another's goal does not stop there to let it by
NEARER_M = 0.01  # [m] a path nearer than this to a thing beside the robot comes nearer to it


def _robot_rect(scene: Scene, robot_id: str) -> Rect:
    p = scene.base_pose(robot_id)
    fx, fy = scene.robot(robot_id).profile.footprint
    return Rect(robot_id, p.position[0], p.position[1], p.yaw, fx / 2, fy / 2)


def unmapped_rects(scene: Scene, robot_id: str) -> list[Rect]:
    """Other robots' footprints and objects lying on the floor (not on or in any robot)."""
    robots = [_robot_rect(scene, r) for r in scene.robots]
    out = [r for r in robots if r.name != robot_id]
    for oid in scene.object_bodies:
        p = scene.object_pose(oid)
        if p.position[2] > FLOOR_OBJECT_Z:
            continue
        xy = p.t[None, :2]
        if any(r.distance(xy)[0] <= 0.0 for r in robots):
            continue
        size = scene.world.objects[oid].size
        half = max(size[0], size[1]) / 2  # conservative: its largest half extent both ways
        out.append(Rect(oid, p.position[0], p.position[1], p.yaw, half, half))
    return out


_GOALS: dict[int, dict[str, Pose]] = {}  # per scene (its id): robot -> goal, while it drives


@contextmanager
def heading_for(scene: Scene, robot_id: str, goal: Pose) -> Iterator[None]:
    """While the block runs, ``robot_id`` drives to the floor pose ``goal`` (its base pose)."""
    goals = _GOALS.setdefault(id(scene), {})
    goals[robot_id] = goal
    try:
        yield
    finally:
        goals.pop(robot_id, None)
        if not goals:
            _GOALS.pop(id(scene), None)
        wait_for(scene, robot_id, None)
        drives_round(scene, robot_id, None)
        going_along(scene, robot_id, None)


_WAYS: dict[int, dict[str, Callable[[float], list[Pose]]]] = {}  # per scene: robot -> its way


def going_along(scene: Scene, robot_id: str, way: Callable[[float], list[Pose]] | None) -> None:
    """``robot_id`` drives along the way that ``way(ahead)`` gives: its base poses over the
    next ``ahead`` [m] from where it is, none when it is not driving a route now (None: it
    drives no way now)."""
    _mark(_WAYS, scene, robot_id, way)


def way_of(scene: Scene, robot_id: str, ahead: float) -> list[Pose]:
    """The base poses of ``robot_id`` over the next ``ahead`` [m] of the route it drives
    (:func:`going_along`); none when it drives none."""
    way = _WAYS.get(id(scene), {}).get(robot_id)
    return [] if way is None else way(ahead)


def stands_in_way(scene: Scene, robot_id: str, other: str, way: list[Pose], margin: float) -> bool:
    """Whether ``robot_id``'s footprint where it stands comes within ``margin`` [m] of the
    footprint of ``other`` at any of ``way`` (its base poses ahead): waiting here, it would
    stand in ``other``'s way."""
    footprint = scene.robot(other).profile.footprint
    mine = _rect_points(_robot_rect(scene, robot_id))
    return any(
        float(np.min(Rect.of_base(other, p, footprint).distance(mine))) < margin for p in way
    )


def way_rects(scene: Scene, robot_id: str, other: str, way: list[Pose], clear: float) -> list[Rect]:
    """The footprints of ``other`` along ``way`` (its base poses ahead) as obstacles for
    ``robot_id``'s route, but those within ``clear`` [m] of where ``robot_id`` stands: a route
    round them sets out from here and keeps out of the rest of ``other``'s way."""
    footprint = scene.robot(other).profile.footprint
    here = scene.base_pose(robot_id).t[None, :2]
    rects = (Rect.of_base(f"{other}@{k}", p, footprint) for k, p in enumerate(way))
    return [r for r in rects if float(r.distance(here)[0]) >= clear]


_WAITS: dict[int, dict[str, str]] = {}  # per scene (its id): robot -> the robot it waits for
_ROUNDS: dict[int, dict[str, str]] = {}  # per scene: robot -> the robot it drives round
_MARKS = (_WAITS, _ROUNDS)  # what yields_to reads: waiting for the other, or driving round it


def wait_for(scene: Scene, robot_id: str, other: str | None) -> None:
    """``robot_id`` stands waiting for ``other`` in its way (None: it waits for no one now)."""
    _mark(_WAITS, scene, robot_id, other)


def drives_round(scene: Scene, robot_id: str, other: str | None) -> None:
    """``robot_id`` drives round ``other``, which stood in its way (None: round no one now)."""
    _mark(_ROUNDS, scene, robot_id, other)


def _mark(table: dict[int, dict[str, T]], scene: Scene, robot_id: str, value: T | None) -> None:
    """Set (or, None, clear) ``robot_id``'s entry of ``table`` for ``scene``."""
    marks = table.setdefault(id(scene), {})
    if value is None:
        marks.pop(robot_id, None)
    else:
        marks[robot_id] = value
    if not marks:
        table.pop(id(scene), None)


def yields_to(scene: Scene, robot_id: str, other: str) -> bool:
    """Whether ``robot_id``, waiting for ``other`` in its way, keeps waiting while ``other``
    drives round it: ``other`` waits for it too, or has set out round it (:func:`drives_round`),
    and has the way (robots give way by id, the greater to the lesser, as in :func:`crossing`).
    Without this, two robots that each stand in the other's way both drive round at once, often
    into each other's way again (the one that waited on saw the other set out, not yet moving:
    standing still). Not where it stands next to the goal of ``other`` (:func:`beside_goal`):
    waiting there keeps ``other`` from its goal, so it drives round."""
    if other >= robot_id or all(t.get(id(scene), {}).get(other) != robot_id for t in _MARKS):
        return False
    return not beside_goal(scene, robot_id, other)


def beside_goal(scene: Scene, robot_id: str, other: str) -> bool:
    """Whether ``robot_id`` stands within ``BESIDE_GOAL_M`` of where ``other`` is driving to:
    there, waiting for ``other`` keeps it from its goal, so ``robot_id`` drives on or round."""
    goal = _GOALS.get(id(scene), {}).get(other)
    if goal is None:
        return False
    fx, fy = scene.robot(other).profile.footprint
    there = Rect(other, goal.position[0], goal.position[1], goal.yaw, fx / 2, fy / 2)
    here = _robot_rect(scene, robot_id)
    return float(np.min(here.distance(_rect_points(there)))) < BESIDE_GOAL_M


def goal_rects(scene: Scene, robot_id: str) -> list[Rect]:
    """The footprints of the other robots at the goals they are driving to."""
    out = []
    for rid, goal in sorted(_GOALS.get(id(scene), {}).items()):
        if rid != robot_id:
            fx, fy = scene.robot(rid).profile.footprint
            out.append(Rect(rid, goal.position[0], goal.position[1], goal.yaw, fx / 2, fy / 2))
    return out


def floor_map(scene: Scene, robot_id: str, *, goals: bool = False) -> FloorMap:
    """The map for planning ``robot_id``'s route: static map plus what is unmapped now, and with
    ``goals`` the other robots' footprints where they are driving to."""
    size = scene.world.floor
    extra = goal_rects(scene, robot_id) if goals else []
    return FloorMap(
        (float(size[0]), float(size[1])),
        (*static_rects(scene.world), *unmapped_rects(scene, robot_id), *extra),
    )


def _rect_points(r: Rect) -> np.ndarray:
    pose = Pose.from_xyz_yaw(r.x, r.y, 0.0, r.yaw)
    return footprint_points(pose, (2 * r.hx, 2 * r.hy), step=0.1)


def first_in_way(
    scene: Scene, robot_id: str, poses: list[Pose], margin: float, *, departing: bool = False
) -> tuple[str, tuple[float, float]] | None:
    """The first unmapped thing (name, position) within ``margin`` [m] of the robot's footprint
    at any of ``poses`` (its path ahead, from where it stands), or None. ``departing``: the path
    is a departure leg (out of a start without room to turn; ``legs.Leg.depart``), which may
    begin next to something as long as it moves away from it: a thing within ``margin`` at the
    first pose already, and standing (a robot slower than :data:`MOVING`), is then in the way
    only where the path comes nearer to it (by :data:`NEARER_M`). Two robots that stopped that
    close each stood in the other's way from where it was, and neither could move (a generated
    floor of six robots, seed 25); anywhere else, driving on so close touched (seed 21). Where
    the heading turns from one pose to the next, the footprint turning in place is checked too
    (:func:`_with_turns`: a Little Helper's corners sweep out of its flanks as it turns)."""
    footprint = scene.robot(robot_id).profile.footprint
    things = [(r, _rect_points(r)) for r in unmapped_rects(scene, robot_id)]
    poses = _with_turns(poses)
    gaps = np.array(
        [
            [float(np.min(Rect.of_base(robot_id, p, footprint).distance(pts))) for _, pts in things]
            for p in poses
        ]
    ).reshape(len(poses), len(things))
    if not gaps.size:
        return None
    start = gaps[0]
    beside = (start < margin) & departing
    if beside.any():
        beside &= np.array([not _moving(scene, r.name) for r, _ in things], dtype=bool)
    hits = np.argwhere(np.where(beside, gaps < start - NEARER_M, gaps < margin))
    if not len(hits):
        return None
    r = things[int(hits[0][1])][0]  # the first pose's first thing (row-major)
    return r.name, (r.x, r.y)


def _moving(scene: Scene, name: str) -> bool:
    """Whether ``name`` is a robot whose base drives faster than :data:`MOVING` [m/s]."""
    if name not in scene.robots:
        return False
    vx, vy, _ = (float(v) for v in scene.data.qvel[scene.robot(name).base_dof])
    return math.hypot(vx, vy) >= MOVING


def _with_turns(poses: list[Pose], step: float = math.radians(10.0)) -> list[Pose]:
    """``poses`` with the headings a base turning in place passes through where the heading
    changes by more than ``step`` [rad] from one pose to the next (at the first one's position:
    the driver turns before it drives on)."""
    out = poses[:1]
    for a, b in itertools.pairwise(poses):
        turn = math.remainder(b.yaw - a.yaw, 2 * math.pi)
        n = int(abs(turn) / step)
        x, y = float(a.position[0]), float(a.position[1])
        out += [Pose.from_xyz_yaw(x, y, 0.0, a.yaw + turn * k / (n + 1)) for k in range(1, n + 1)]
        out.append(b)
    return out


def crossing(
    scene: Scene, robot_id: str, ahead: list[tuple[float, Pose]], margin: float, but: str = ""
) -> str | None:
    """The first other robot, driving, that this one gives way to: on at its present velocity,
    its footprint comes within ``margin`` [m] of this robot's at the same time on the way ahead
    (``ahead``: (seconds from now, base pose)). Robots give way by id (the greater to the
    lesser), so that of two robots about to cross one drives on and the other waits: both
    waiting would each see the other standing and drive on again, together. None gives way
    where it stands next to the goal of the other (:func:`beside_goal`): it drives on, out of
    the way the other needs; nor to ``but`` (a robot whose way its route goes round)."""
    fx, fy = scene.robot(robot_id).profile.footprint
    for rid in sorted(scene.robots):
        if rid >= robot_id:
            break  # those it has the way before
        h = scene.robot(rid)
        vx, vy, w = (float(v) for v in scene.data.qvel[h.base_dof])
        if math.hypot(vx, vy) < MOVING or rid == but:
            continue
        if beside_goal(scene, robot_id, rid):
            continue  # stopping here would stand where it is going: drive on, out of its way
        p = scene.base_pose(rid)
        ox, oy = h.profile.footprint
        for t, pose in ahead:
            there = Pose.from_xyz_yaw(
                p.position[0] + vx * t, p.position[1] + vy * t, 0.0, p.yaw + w * t
            )
            other = _rect_points(
                Rect(rid, there.position[0], there.position[1], there.yaw, ox / 2, oy / 2)
            )
            me = Rect(robot_id, pose.position[0], pose.position[1], pose.yaw, fx / 2, fy / 2)
            if float(np.min(me.distance(other))) < margin:
                return rid
    return None
