"""The floor map and path planning for navigation: A* on a grid graph over the free floor.

Obstacles are oriented rectangles on the floor (:class:`skills.floor.FloorMap`, shared with the
choice of parking spots): tables, obstacles, other robots' footprints, objects lying on the
floor. A grid cell is free when its clearance (distance to the nearest
obstacle or floor edge) is at least the robot's circumscribed radius plus a margin, so that the
robot may turn in place anywhere on the graph. Start and goal poses near tables (a docked robot)
are joined to the graph by straight legs along their headings: a departure leg driven in
reverse and a final approach leg driven forward (a start with no short way out along its
heading, a base stopped along a table, first turns in place where it sweeps free: the
departure's heading is then another).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.sim.base import grid
from skills.floor import FloorMap, Points, footprint_grid, footprint_points

LEG_CHUNK = 8  # footprints checked at once along a leg
CUSHION = 0.01  # [m] kept over the reach when leaving out rectangles (:func:`within`)
BOUND_SLACK = 1e-9  # [m] over the clearance grid's bound (rounding)
SHORT_DEPARTURE_M = 0.6  # [m] a way out of a start pose longer than this: a turn may shorten it
TURN_STEP = math.radians(15)  # [rad] the turns in place looked at for a shorter way out
TURN_SWEEP = math.radians(5)  # [rad] the footprint checked every this much of a turn
TURN_CLEAR = 0.02  # [m] kept by the footprint turning in place out of a start pose


def footprint_clearance(fmap: FloorMap, pose: Pose, footprint: tuple[float, float]) -> float:
    """Distance [m] from a base's footprint at ``pose`` to the nearest obstacle (0 touching)."""
    return float(np.min(fmap.clearance(footprint_points(pose, footprint))))


def footprints_clearance(
    fmap: FloorMap, xy: Points, yaw: float, footprint: tuple[float, float]
) -> NDArray[np.float64]:
    """:func:`footprint_clearance` [m] of a base at each of the positions ``xy`` (m, 2), all
    with the heading of ``Pose.from_xyz_yaw(x, y, 0, yaw)``: the same numbers, in one call."""
    heading = Pose.from_xyz_yaw(0.0, 0.0, 0.0, yaw).yaw
    # footprint_points' own arithmetic for each position, term by term (the numbers are equal)
    gx, gy = footprint_grid(footprint)  # (k,)
    c, s = math.cos(heading), math.sin(heading)
    x = xy[:, 0, None] + c * gx - s * gy  # (m, k)
    y = xy[:, 1, None] + s * gx + c * gy
    pts = np.stack([x.ravel(), y.ravel()], axis=1)
    return fmap.clearance(pts).reshape(len(xy), len(gx)).min(axis=1)


def leg_is_free(
    fmap: FloorMap,
    start: Pose,
    end: Pose,
    footprint: tuple[float, float],
    margin: float,
    *,
    from_contact: bool = False,
) -> bool:
    """Whether the footprint swept from ``start`` to ``end`` (same heading) keeps ``margin``
    (checked every 5 cm at most); ``from_contact``: a start closer than that (a base that
    stopped touching something) is allowed, as long as the leg never gets closer than it
    starts."""
    n = max(2, math.ceil(start.distance(end) / 0.05) + 1)
    need = margin
    if from_contact:
        need = min(margin, footprint_clearance(fmap, start, footprint) - 1e-4)
    a = (np.arange(n) / (n - 1))[:, None]
    xy = start.t[:2] * (1 - a) + end.t[:2] * a  # (n, 2)
    near = within(fmap, xy, math.hypot(*footprint) / 2 + need)
    yaw = start.yaw
    for k in range(0, n, LEG_CHUNK):  # in order, so that a leg blocked early is seen early
        if np.any(footprints_clearance(near, xy[k : k + LEG_CHUNK], yaw, footprint) < need):
            return False
    return True


def within(fmap: FloorMap, xy: Points, reach: float) -> FloorMap:
    """``fmap`` with only the rectangles that may come within ``reach`` [m] of a point ``xy``
    (n, 2): every other one is farther (by ``CUSHION`` at least) from all of them, so a
    clearance compared with ``reach`` or less compares the same on either map."""
    if not fmap.rects:
        return fmap
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    x, y, radius = _discs(fmap)
    dx = np.maximum(np.maximum(lo[0] - x, x - hi[0]), 0.0)
    dy = np.maximum(np.maximum(lo[1] - y, y - hi[1]), 0.0)
    keep = np.hypot(dx, dy) - radius <= reach + CUSHION
    return FloorMap(fmap.size, tuple(r for r, k in zip(fmap.rects, keep, strict=True) if k))


@functools.lru_cache(maxsize=64)
def _discs(fmap: FloorMap) -> tuple[NDArray[np.float64], ...]:
    """The centres (x, y) [m] of the map's rectangles and the radii [m] of discs round them."""
    rows = np.array([(r.x, r.y, math.hypot(r.hx, r.hy)) for r in fmap.rects]).reshape(-1, 3)
    return rows[:, 0], rows[:, 1], rows[:, 2]


def along(pose: Pose, d: float) -> Pose:
    """The floor pose ``d`` [m] ahead of ``pose`` along its heading (behind when d < 0)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return Pose.from_xyz_yaw(pose.position[0] + c * d, pose.position[1] + s * d, 0.0, pose.yaw)


def leg_point(
    fmap: FloorMap,
    pose: Pose,
    sign: float,
    radius: float,
    footprint: tuple[float, float],
    d_min: float,
    d_max: float = 2.0,
    *,
    from_contact: bool = False,
) -> Pose | None:
    """The nearest pose at least ``d_min`` [m] along ``sign`` * heading from ``pose`` (in 5 cm
    steps up to ``d_max``) whose clearance is ``radius`` and whose straight leg from ``pose`` is
    free (see :func:`leg_is_free` for ``from_contact``); None if none."""
    ds = []
    d = d_min
    while d <= d_max + 1e-9:
        ds.append(sign * d)
        d += 0.05
    if not ds:
        return None
    yaw = pose.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    x, y = pose.position[0], pose.position[1]
    pts = np.array([(x + c * e, y + s * e) for e in ds])  # as along(pose, e)
    for k in np.flatnonzero(fmap.clearance(pts) >= radius):
        p = Pose.from_xyz_yaw(float(pts[k, 0]), float(pts[k, 1]), 0.0, yaw)
        if leg_is_free(fmap, pose, p, footprint, 0.005, from_contact=from_contact):
            return p
    return None


@dataclass(frozen=True)
class Departure:
    """Where a departure leg ends (``pose``, same heading as the start) and its direction:
    ``sign`` -1 backwards, +1 forwards."""

    pose: Pose
    sign: float


def departure(
    fmap: FloorMap,
    start: Pose,
    radius: float,
    footprint: tuple[float, float],
    sweep_margin: float = 0.0,
) -> Departure | None:
    """Out of a start pose without room to turn, to the nearest pose that has it: backwards
    along the heading (out of a docking pose), else forwards; the leg may begin touching
    something, as long as it moves away from it. None when neither way is free.

    Where that way is longer than ``SHORT_DEPARTURE_M`` (a base that stopped turned along a
    table, say), the least turn in place (in ``TURN_STEP`` steps) after which the way out is
    short is taken instead, if the footprint turning there keeps ``sweep_margin`` [m] (what the
    arm reaches beyond it) over :data:`TURN_CLEAR`: the departure's pose then has that heading
    and the driver turns before it drives the leg."""
    out = _departure_along(fmap, start, radius, footprint, from_contact=True)
    if out is not None and out.pose.distance(start) <= SHORT_DEPARTURE_M:
        return out
    for turned in _free_turns(fmap, start, footprint, sweep_margin + TURN_CLEAR):
        p = _departure_along(fmap, turned, radius, footprint, from_contact=False)
        if p is not None and p.pose.distance(start) <= SHORT_DEPARTURE_M:
            return p
    return out


def _departure_along(
    fmap: FloorMap,
    start: Pose,
    radius: float,
    footprint: tuple[float, float],
    *,
    from_contact: bool,
) -> Departure | None:
    for sign in (-1.0, 1.0):
        p = leg_point(fmap, start, sign, radius, footprint, 0.05, from_contact=from_contact)
        if p is not None:
            return Departure(p, sign)
    return None


def _free_turns(
    fmap: FloorMap, start: Pose, footprint: tuple[float, float], margin: float
) -> list[Pose]:
    """The start pose turned in place by every multiple of ``TURN_STEP`` that the footprint
    sweeps keeping ``margin`` [m] (each way until the first that does not), least turn first."""
    x, y = float(start.position[0]), float(start.position[1])
    xy = np.array([[x, y]])
    near = within(fmap, xy, math.hypot(*footprint) / 2 + margin)
    per = round(TURN_STEP / TURN_SWEEP)
    reach: dict[float, list[Pose]] = {}
    for way in (1.0, -1.0):
        for k in range(1, round(math.pi / TURN_SWEEP) + 1):
            yaw = start.yaw + way * k * TURN_SWEEP
            if float(footprints_clearance(near, xy, yaw, footprint)[0]) < margin:
                break
            if k % per == 0:
                reach.setdefault(k * TURN_SWEEP, []).append(Pose.from_xyz_yaw(x, y, 0.0, yaw))
    return [p for turn in sorted(reach) for p in reach[turn]]


@functools.lru_cache(maxsize=8)
def clearance_grid(fmap: FloorMap, res: float) -> NDArray[np.float64]:
    """:meth:`FloorMap.clearance` [m] at the centre of every cell (nx, ny) of side ``res`` [m]
    (cached: read-only)."""
    nx_, ny_ = int(fmap.size[0] / res), int(fmap.size[1] / res)
    gx, gy = np.meshgrid((np.arange(nx_) + 0.5) * res, (np.arange(ny_) + 0.5) * res, indexing="ij")
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    out = fmap.clearance(pts).reshape(nx_, ny_)
    out.setflags(write=False)
    return out


@functools.lru_cache(maxsize=8)
def grid_graph(fmap: FloorMap, radius: float, res: float) -> grid.Grid:
    """8-connected graph of free cells (clearance >= ``radius``); edge weight = length [m]
    times a penalty up to 2x for cells within 0.3 m of the clearance limit (:mod:`grid`).
    Cached (the last 8 maps: the layout's, reused by every route estimate on it): the graph
    is shared, not to be changed."""
    clear = clearance_grid(fmap, res)
    penalty = 1.0 + np.clip((radius + 0.3 - clear) / 0.3, 0.0, 1.0)
    return grid.build(clear >= radius, penalty, res)


def segment_free(fmap: FloorMap, a: Points, b: Points, radius: float) -> bool:
    """Whether the straight segment a-b keeps clearance ``radius`` [m] all along."""
    return bool(segments_free(fmap, a, [b], radius)[0])


def _samples(a: Points, b: Points) -> Points:
    """The points every 5 cm at most along the segment a-b, its ends included, (n, 2)."""
    n = max(2, math.ceil(float(np.linalg.norm(b - a)) / 0.05) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    return a[None, :] * (1 - t) + b[None, :] * t


def segments_free(
    fmap: FloorMap, a: Points, ends: Sequence[Points], radius: float, res: float | None = None
) -> list[bool]:
    """:func:`segment_free` of the segments from ``a`` to each of ``ends``, in one clearance call
    (on the rectangles that may come within ``radius``). With ``res``, a segment with a point
    that the clearance grid of that cell side (:func:`clearance_grid`) shows to be closer than
    ``radius`` is blocked without that call: the clearance changes by no more than the distance
    moved, so a point at ``d`` [m] from a cell centre of clearance below ``radius - d`` has
    clearance below ``radius`` too (the answers are the same)."""
    samples = [_samples(a, b) for b in ends]
    todo = list(range(len(ends)))
    if res is not None:
        sure = _surely_closer(fmap, res, np.concatenate(samples), radius)
        cuts = np.cumsum([len(x) for x in samples])[:-1]
        todo = [k for k, s in enumerate(np.split(sure, cuts)) if not s.any()]
    out = [False] * len(ends)
    if todo:
        pts = np.concatenate([samples[k] for k in todo])
        clear = within(fmap, pts, radius).clearance(pts) >= radius
        cuts = np.cumsum([len(samples[k]) for k in todo])[:-1]
        for k, c in zip(todo, np.split(clear, cuts), strict=True):
            out[k] = bool(c.all())
    return out


def _surely_closer(fmap: FloorMap, res: float, pts: Points, radius: float) -> NDArray[np.bool_]:
    """Per point (n, 2): whether the clearance grid bounds its clearance below ``radius``."""
    clear = clearance_grid(fmap, res)
    i = np.clip(np.floor(pts[:, 0] / res).astype(np.int64), 0, clear.shape[0] - 1)
    j = np.clip(np.floor(pts[:, 1] / res).astype(np.int64), 0, clear.shape[1] - 1)
    off = np.hypot(pts[:, 0] - (i + 0.5) * res, pts[:, 1] - (j + 0.5) * res)
    return clear[i, j] + off + BOUND_SLACK < radius


def shortcut(
    fmap: FloorMap, pts: list[Points], radius: float, res: float | None = None
) -> list[Points]:
    """String-pulling: keep a waypoint only where the straight line to a later one is blocked
    (``res``: see :func:`segments_free`)."""
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = i + 1  # the farthest point the straight line reaches, checked from the last one
        for top in range(len(pts) - 1, i + 1, -LEG_CHUNK):
            ends = list(range(top, max(i + 1, top - LEG_CHUNK), -1))
            free = segments_free(fmap, pts[i], [pts[e] for e in ends], radius, res)
            if any(free):
                j = ends[free.index(True)]
                break
        out.append(pts[j])
        i = j
    return out


def plan_route(
    fmap: FloorMap, a: Pose, b: Pose, radius: float, res: float = 0.1
) -> list[Points] | None:
    """A polyline (list of (2,) points) from ``a`` to ``b`` over the free floor, or None."""
    pa, pb = a.t[:2], b.t[:2]
    if segment_free(fmap, pa, pb, radius):
        return [pa, pb]
    g = grid_graph(fmap, radius, res)
    ca, cb = grid.nearest(g, pa), grid.nearest(g, pb)
    if ca is None or cb is None:
        return None
    nodes = grid.astar(g, ca, cb)
    if nodes is None:
        return None
    mid = [np.array([(g.ci[n] + 0.5) * res, (g.cj[n] + 0.5) * res]) for n in nodes]
    return shortcut(fmap, [pa, *mid, pb], radius * 0.98, res)
