"""Parking: where a robot can stand out of everyone's way (off every station).

Candidates lie behind and beside where the robot stands now (0.8-2.4 m back, up to 2 m aside),
then anywhere on a 0.5 m grid of the floor, same heading, nearest first. A candidate is free when
the robot's footprint (grown by ``CLEARANCE``) stays on the floor and off every table, obstacle
and station approach (the docking area behind a station point and the way into it), far enough
from every other robot, with room to turn in place there, and when standing there cuts no way
on the floor (:mod:`skills.floor`): every station's way in, every other robot's way out and the
spot itself stay connected for the largest robot as they were before.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

from domain.actions import ActionSchema, Param
from domain.predicates import OFF_STATION
from domain.world.model import World
from domain.world.pose import Pose
from skills import floor
from skills.context import SkillContext
from skills.failures import DriveFailed, DriveFailure
from skills.geometry import rectangles_overlap
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome
from skills.skill import Skill

CLEARANCE = 0.15  # [m] around the footprint
APPROACH = (2.6, 1.0)  # the docking area and the way into it behind a station point [m]
BACK = (0.8, 1.6, 2.4)  # [m]
ASIDE = (0.0, 1.2, -1.2, 2.0, -2.0)  # [m]
GRID_STEP = 0.5  # [m] the floor-wide candidates
PARK_TRIES = 3  # parking spots tried, nearest first
AROUND = 20  # [cells] round the cells a parked robot takes: where a way may go round them
MAX_CHECKED = 40  # candidates whose ways on the floor are checked, at most (about 30 ms each)
Profiles = Mapping[str, RobotProfile]  # by robot model name


def _rect(center: Pose, size: tuple[float, float]) -> np.ndarray:
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.array(size) / 2
    c, s = math.cos(center.yaw), math.sin(center.yaw)
    return half @ np.array([[c, s], [-s, c]]) + np.array(center.position[:2])


def _blocked(world: World) -> tuple[list[np.ndarray], np.ndarray]:
    """The quads no parked robot may overlap (tables, obstacles, station approaches) and their
    :func:`_reach`; kept per layout (the same entity objects: a world changes by replacing
    them), as parking is asked for again and again on one floor."""
    tables = [s for s in world.surfaces.values() if s.carried_by is None]
    layout = (*world.obstacles.values(), *tables, *world.stations.values())
    key = tuple(id(e) for e in layout)
    hit = _LAYOUTS.get(key)
    if hit is not None and all(a is b for a, b in zip(hit[0], layout, strict=True)):
        return hit[1], hit[2]
    out = [_rect(o.pose, (o.size[0], o.size[1])) for o in world.obstacles.values()]
    for s in tables:
        out.append(_rect(s.origin @ Pose((s.size[0] / 2, s.size[1] / 2, 0.0)), s.size))
    for st in world.stations.values():
        out.append(_rect(st.pose @ Pose((-APPROACH[0] / 2, 0.0, 0.0)), APPROACH))
    _LAYOUTS[key] = (layout, out, _reach(out))
    while len(_LAYOUTS) > 8:
        del _LAYOUTS[next(iter(_LAYOUTS))]
    return out, _LAYOUTS[key][2]


_LAYOUTS: dict[tuple[int, ...], tuple[tuple[object, ...], list[np.ndarray], np.ndarray]] = {}


def footprint(profile: RobotProfile) -> tuple[float, float]:
    reach = profile.model.reach
    return reach.footprint if reach is not None else (1.0, 1.0)


def _candidates(world: World, here: Pose) -> Iterator[Pose]:
    near = [here @ Pose((-back, aside, 0.0)) for back in BACK for aside in ASIDE]
    yield from sorted(near, key=lambda p: p.distance(here))
    cells = _grid((float(world.floor[0]), float(world.floor[1])))
    # as Pose.distance to each cell's pose (the same floats: the squares summed in order)
    d = cells - here.t
    far = np.sqrt((d * d).sum(axis=1)).tolist()
    yaw = here.yaw
    for k in sorted(range(len(cells)), key=far.__getitem__):
        yield Pose.from_xyz_yaw(float(cells[k, 0]), float(cells[k, 1]), 0.0, yaw)


@functools.lru_cache(maxsize=8)
def _grid(size: tuple[float, float]) -> np.ndarray:
    """The floor-wide candidates' points (n, 3) [m] (z = 0), row by row (read-only)."""
    xs = np.arange(GRID_STEP, size[0], GRID_STEP)
    ys = np.arange(GRID_STEP, size[1], GRID_STEP)
    out = np.array([(float(x), float(y), 0.0) for x in xs for y in ys]).reshape(-1, 3)
    out.setflags(write=False)
    return out


def parking_poses(
    world: World,
    robot_id: str,
    profiles: Profiles,
    near: Pose | None = None,
    tries: int = PARK_TRIES,
) -> list[Pose]:
    """Up to ``tries`` free parking poses for the robot, nearest first to where it stands, or
    to ``near`` (empty when there is none)."""
    robot = world.robot(robot_id)
    size = footprint(profiles[robot.model])
    grown = (size[0] + 2 * CLEARANCE, size[1] + 2 * CLEARANCE)
    radius = math.hypot(*grown) / 2
    blocked, reach = _blocked(world)
    others = {r.id: footprint(profiles[r.model]) for r in world.robots.values() if r.id != robot_id}
    wide = max(profiles[r.model].drive_radius for r in world.robots.values())
    ways = _views(world, others, wide)
    out: list[Pose] = []
    checked = 0  # candidates whose ways were checked (a few floor fills each)
    for pose in _candidates(world, robot.pose if near is None else near):
        x, y = pose.position[:2]
        if not (radius <= x <= world.floor[0] - radius and radius <= y <= world.floor[1] - radius):
            continue
        quad = _rect(pose, grown)
        if any(rectangles_overlap(quad, blocked[i]) for i in _near(reach, x, y, radius)):
            continue
        if any(pose.distance(world.robot(o).pose) < radius + 0.8 for o in others):
            continue
        if not ways[0].room_at(pose):
            continue
        checked += 1
        there = floor.rect_clear(floor.Rect.of_base(robot_id, pose, size), ways[0].size, wide)
        window = _around(there)
        if all(w.kept(there, window) for w in ways):
            out.append(pose)
        if len(out) == tries or checked == MAX_CHECKED:
            break
    return out


def _around(there: np.ndarray) -> tuple[slice, slice] | None:
    """The window of grid cells round those ``there`` lacks, ``AROUND`` cells wider on every
    side (within the grid); None when it lacks none."""
    ii, jj = np.nonzero(~there)
    if not len(ii):
        return None
    n, m = there.shape
    return (
        slice(max(int(ii.min()) - AROUND, 0), min(int(ii.max()) + AROUND + 1, n)),
        slice(max(int(jj.min()) - AROUND, 0), min(int(jj.max()) + AROUND + 1, m)),
    )


def _reach(quads: Sequence[np.ndarray]) -> np.ndarray:
    """Each quad's centre and circumscribed radius (n, 3) [m]."""
    if not quads:
        return np.zeros((0, 3))
    c = np.array([q.mean(axis=0) for q in quads])
    r = np.array([np.linalg.norm(q - q.mean(axis=0), axis=1).max() for q in quads])
    return np.column_stack([c, r])


def _near(reach: np.ndarray, x: float, y: float, radius: float) -> Iterator[int]:
    """The quads whose circumscribed circles meet the disc of ``radius`` at (x, y): the only
    ones a quad within that disc may overlap."""
    d = np.hypot(reach[:, 0] - x, reach[:, 1] - y)
    yield from (int(i) for i in np.nonzero(d <= reach[:, 2] + radius + 1e-9)[0])


def _views(world: World, others: Mapping[str, tuple[float, float]], wide: float) -> list[_Ways]:
    """The ways to keep, seen with the static layout only (the other robots will move), and, for
    each other robot, with the others standing where they are: the way into every station (the
    first point of a region behind the station point) and that robot's way out (the first such
    point behind or ahead of it), found along a straight way that a body passes."""
    static = floor.world_map(world)
    half = max([f[1] for f in others.values()], default=0.0) / 2
    free = floor.clearance_grid(static) >= wide
    bodies = {
        rid: floor.rect_clear(floor.Rect.of_base(rid, world.robot(rid).pose, f), static.size, wide)
        for rid, f in others.items()
    }
    labels: dict[bytes, floor.Regions] = {}  # shared by the views: many see the same cells
    views = [_Ways(free, wide, static.size, labels)]
    masks = list(bodies.values())  # in the order of others
    head = [free]  # head[k]: free and the bodies before k; tail[k]: the bodies from k on
    for b in masks:
        head.append(head[-1] & b)
    tail = [np.ones_like(free)]
    for b in reversed(masks):
        tail.append(tail[-1] & b)
    tail.reverse()
    for k in range(len(masks)):  # the view of the k-th other robot: every body but its own
        views.append(_Ways(head[k] & tail[k + 1], wide, static.size, labels))
    ins = _WaysIn(world, static, free.shape, bodies, half)
    ways_in: dict[int, list[tuple[float, float]]] = {}  # per regions (by id: they are shared)
    for view, sees in zip(views, [(), *((o for o in others if o != rid) for rid in others)], strict=True):  # fmt: skip
        if id(view.before) not in ways_in:
            ways_in[id(view.before)] = ins.of(view.before, tuple(sees))
        view.anchors += ways_in[id(view.before)]
    for rid, view in zip(others, views[1:], strict=True):
        view.anchors += floor.way_out(
            static, view.before, world.robot(rid).pose, others[rid][1] / 2
        )
    return views


class _WaysIn:
    """The stations' ways in (:func:`skills.floor.way_in`) in the views of one parking check.
    A way in depends on the view's cells along the line behind its station (a point is in a
    region where its cell is free) and a view's cells are the static view's less the bodies it
    sees: so views whose bodies near a station are the same share its way in, and a view where
    the static view's point is free has that point (no point before it is free)."""

    REACH = 3.2  # [m] about a station: the cells of every point of its line (within 3 m)

    def __init__(
        self,
        world: World,
        static: floor.FloorMap,
        shape: tuple[int, ...],
        bodies: Mapping[str, np.ndarray],
        half: float,
    ) -> None:
        self.static, self.half = static, half
        self.poses = [st.pose for st in world.stations.values()]
        near = [self._window(p, shape) for p in self.poses]
        # per body, the stations whose cells near it lacks
        self.touch = {o: {k for k, w in enumerate(near) if not b[w].all()} for o, b in bodies.items()}  # fmt: skip
        self.memo: dict[tuple[int, frozenset[str]], list[tuple[float, float]]] = {}
        self.first: list[list[tuple[float, float]]] = []  # the static view's

    def _window(self, pose: Pose, shape: tuple[int, ...]) -> tuple[slice, slice]:
        x, y, r, g = float(pose.t[0]), float(pose.t[1]), self.REACH, floor.GRID
        i0, i1 = max(0, math.floor((x - r) / g)), min(shape[0], math.floor((x + r) / g) + 1)
        j0, j1 = max(0, math.floor((y - r) / g)), min(shape[1], math.floor((y + r) / g) + 1)
        return slice(i0, max(i0, i1)), slice(j0, max(j0, j1))

    def of(self, regions: floor.Regions, seen: tuple[str, ...]) -> list[tuple[float, float]]:
        """The ways in of every station in the view of ``regions`` that sees the bodies of
        ``seen`` (the static view first: no bodies)."""
        if not self.first:
            self.first = [floor.way_in(self.static, regions, p, self.half) for p in self.poses]
        out: list[tuple[float, float]] = []
        for k, pose in enumerate(self.poses):
            key = (k, frozenset(o for o in seen if k in self.touch[o]))
            if key not in self.memo:
                first = self.first[k]
                if not key[1] or not first or regions.at(first[0]):
                    self.memo[key] = first
                else:
                    self.memo[key] = floor.way_in(self.static, regions, pose, self.half)
            out += self.memo[key]
        return out


class _Ways:
    """The ways on a floor for a disc of radius ``wide`` [m]: the cells where it fits (``free``,
    the floor grid's), their regions, anchors (the points that must stay connected) and whether
    a robot standing somewhere keeps them."""

    def __init__(
        self,
        free: np.ndarray,
        wide: float,
        size: tuple[float, float],
        labels: dict[bytes, floor.Regions],
    ) -> None:
        self.free, self.wide, self.size, self.labels = free, wide, size, labels
        self.before = self.label(free)
        self.anchors: list[tuple[float, float]] = []
        self._anchored: tuple[int, set[int]] = (0, set())  # (anchors seen, their regions)
        self._cells: tuple[int, list[tuple[int, int]]] = (0, [])  # (anchors seen, cells in regions)

    def label(self, free: np.ndarray) -> floor.Regions:
        """The regions of the cells ``free``, labelled once for all the views that share
        ``labels`` (the same cells, the same regions)."""
        key = free.tobytes()
        if key not in self.labels:
            self.labels[key] = floor.label(free, self.wide)
        return self.labels[key]

    def room_at(self, pose: Pose) -> bool:
        """Room to turn at ``pose``, in a region with an anchor (a way back to work)."""
        here = self.before.at(pose.t[:2])
        if self._anchored[0] != len(self.anchors):  # anchors added since: their regions again
            self._anchored = (len(self.anchors), {self.before.at(a) for a in self.anchors})
        return bool(here) and here in self._anchored[1]

    def kept(self, there: np.ndarray, near: tuple[slice, slice] | None) -> bool:
        """Whether every two anchors connected now stay connected with a robot standing where
        the cells ``there`` (the grid's) are false: those the disc no longer fits in (all
        within the window ``near``, :func:`_around`)."""
        if near is None:
            return True
        gone = self.free[near] & ~there[near]
        if not gone.any():  # it takes no cell the disc fits in
            return True
        if self._round(gone, self.free[near] & there[near], near):
            return True
        after = self.label(self.free & there)
        return _same_ways(
            [self.before.at(a) for a in self.anchors], [after.at(a) for a in self.anchors]
        )

    def _round(self, gone: np.ndarray, left: np.ndarray, near: tuple[slice, slice]) -> bool:
        """Whether the anchors keep their ways for certain, seen in the window ``near`` alone
        (``gone``: the cells taken there, ``left``: those still free): no anchor is in a cell
        taken and the free cells next to the taken ones are connected within the window. Then
        a way through the taken cells can go round them instead, and the floor's regions need
        not be labelled again (False: they must)."""
        if self._cells[0] != len(self.anchors):  # anchors added since: their cells again
            g = floor.GRID
            cells = [(int(a[0] // g), int(a[1] // g)) for a in self.anchors if self.before.at(a)]
            self._cells = (len(self.anchors), cells)
        (i0, i1), (j0, j1) = (near[0].start, near[0].stop), (near[1].start, near[1].stop)
        for i, j in self._cells[1]:
            if i0 <= i < i1 and j0 <= j < j1 and gone[i - i0, j - j0]:
                return False
        beside = np.zeros_like(gone)  # 4-adjacent to a taken cell (as the regions connect)
        beside[1:, :] |= gone[:-1, :]
        beside[:-1, :] |= gone[1:, :]
        beside[:, 1:] |= gone[:, :-1]
        beside[:, :-1] |= gone[:, 1:]
        border = left & beside
        if not border.any():  # the cells taken were regions of their own, with no anchor
            return True
        return len(np.unique(floor.label(left, self.wide).labels[border])) == 1


def _same_ways(before: Sequence[int], after: Sequence[int]) -> bool:
    """Whether every pair of anchors connected before is connected after."""
    for i, a in enumerate(before):
        if a and not after[i]:
            return False
        for j in range(i):
            if a and a == before[j] and after[i] != after[j]:
                return False
    return True


def park(ctx: SkillContext) -> StepOutcome:
    """Drive the robot to the nearest free parking pose (trying a few)."""
    tried = []
    for pose in parking_poses(ctx.world, ctx.robot, ctx.backend.profiles):
        nav = ctx.primitives.navigate(pose)
        if nav.ok:
            return StepOutcome()
        tried.append(nav)
    failure = DriveFailure.NO_PARKING_SPOT
    return StepOutcome(DriveFailed(failure, ctx.robot, OFF_STATION, spots=tuple(tried)))


class MoveAside(Skill):
    """Make way: an idle robot in another's way drives to a free parking pose. No symbolic
    effect (like scan): planners never choose it; the executor calls it when a drive failed
    because of this robot (a planned move off a station is ``drive_to_station`` with
    ``station = off_station``)."""

    name = "move_aside"
    schemas = (ActionSchema("move_aside", "move_aside", (Param("robot", "robot"),), (), ()),)

    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        return SkillCall.make(self.name, "move_aside", {"robot": ctx.robot})

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        if ctx.world.held_by(ctx.robot) is None:
            ctx.primitives.move_arm_posture("transport", timeout_s=20.0)
        return park(ctx)
