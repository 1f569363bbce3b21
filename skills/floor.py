"""The floor as the world model knows it: what stands on it, how much room is left, and where.

Obstacles are oriented rectangles: tables (surfaces not carried by a robot), obstacles and, when
asked for, the robots' footprints at their believed poses. The same map underlies navigation
(robots.sim.base.map adds what the physics shows) and the choice of parking spots
(:mod:`skills.parking`): :func:`regions` tells which points of the floor a robot of a given
radius can drive between, so that a robot is never parked where it cuts the floor in two.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from domain.world.model import World
from domain.world.pose import Pose

Points = NDArray[np.float64]  # (n, 2)
GRID = 0.1  # [m] cell side of the floor grid used by :func:`regions`
RECT_CUSHION = 0.05  # [m] over a rectangle's reach where rect_clear computes its distances
BROADCAST = 1 << 15  # points x rectangles computed at once, at most (more: one rectangle at a time)


@dataclass(frozen=True)
class Rect:
    """An obstacle on the floor: centre (x, y) [m], heading ``yaw`` [rad], half sizes [m]."""

    name: str
    x: float
    y: float
    yaw: float
    hx: float
    hy: float

    def distance(self, pts: Points) -> NDArray[np.float64]:
        """Distance [m] from each point (n, 2) to the rectangle (0 inside)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = pts[:, 0] - self.x, pts[:, 1] - self.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        qx = np.maximum(np.abs(lx) - self.hx, 0.0)
        qy = np.maximum(np.abs(ly) - self.hy, 0.0)
        return np.hypot(qx, qy)

    @staticmethod
    def of_base(name: str, pose: Pose, footprint: tuple[float, float]) -> Rect:
        """The footprint rectangle (length, width) [m] of a base centred at ``pose``."""
        x, y = float(pose.position[0]), float(pose.position[1])
        return Rect(name, x, y, pose.yaw, footprint[0] / 2, footprint[1] / 2)


@dataclass(frozen=True)
class FloorMap:
    """The floor ``size`` (x, y) [m] with its origin at a corner, and its obstacles."""

    size: tuple[float, float]
    rects: tuple[Rect, ...]

    def clearance(self, pts: Points) -> NDArray[np.float64]:
        """Distance [m] from each point (n, 2) to the nearest obstacle or floor edge."""
        edge = np.minimum.reduce(
            [pts[:, 0], pts[:, 1], self.size[0] - pts[:, 0], self.size[1] - pts[:, 1]]
        )
        out = np.asarray(edge, dtype=float)
        if len(pts) * len(self.rects) > BROADCAST:
            for r in self.rects:
                out = np.minimum(out, r.distance(pts))
            return out
        if not self.rects:
            return out
        # every rectangle at once (as Rect.distance, term by term): (rects, n)
        x, y, c, s, hx, hy = self._table
        dx, dy = pts[None, :, 0] - x, pts[None, :, 1] - y
        qx = np.maximum(np.abs(c * dx + s * dy) - hx, 0.0)
        qy = np.maximum(np.abs(-s * dx + c * dy) - hy, 0.0)
        return np.minimum(out, np.hypot(qx, qy).min(axis=0))

    @functools.cached_property
    def _table(self) -> tuple[NDArray[np.float64], ...]:
        """The rectangles as columns (rects, 1): x, y, cos yaw, sin yaw, half sizes."""
        rows = [(r.x, r.y, math.cos(r.yaw), math.sin(r.yaw), r.hx, r.hy) for r in self.rects]
        return tuple(np.array(col, dtype=float)[:, None] for col in zip(*rows, strict=True))

    def nearest(self, pts: Points) -> list[str]:
        """Name of the obstacle nearest to each point."""
        if not self.rects:
            return ["floor edge"] * len(pts)
        d = np.stack([r.distance(pts) for r in self.rects])
        return [self.rects[int(i)].name for i in np.argmin(d, axis=0)]

    def with_rects(self, extra: Sequence[Rect]) -> FloorMap:
        return FloorMap(self.size, (*self.rects, *extra))


@functools.lru_cache(maxsize=16)
def footprint_grid(
    footprint: tuple[float, float], step: float = 0.05
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The points (x, y), each (k,), covering a footprint rectangle in the base's own frame,
    ``step`` [m] apart at most (cached: read-only)."""
    hx, hy = footprint[0] / 2, footprint[1] / 2
    xs = np.linspace(-hx, hx, max(2, math.ceil(2 * hx / step) + 1))
    ys = np.linspace(-hy, hy, max(2, math.ceil(2 * hy / step) + 1))
    gx, gy = (g.ravel() for g in np.meshgrid(xs, ys))
    gx.setflags(write=False)
    gy.setflags(write=False)
    return gx, gy


def footprint_points(pose: Pose, footprint: tuple[float, float], step: float = 0.05) -> Points:
    """Points (n, 2) covering the footprint rectangle of a base at ``pose`` (world)."""
    gx, gy = footprint_grid(footprint, step)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    x = pose.position[0] + c * gx - s * gy
    y = pose.position[1] + s * gx + c * gy
    return np.stack([x, y], axis=1)


def static_rects(world: World) -> list[Rect]:
    """Tables (surfaces not carried by a robot) and obstacles."""
    out = []
    for s in world.surfaces.values():
        if s.carried_by is not None:
            continue
        top = world.surface_pose(s.id)
        c = top.apply((s.size[0] / 2, s.size[1] / 2, 0.0))
        out.append(Rect(s.id, c[0], c[1], top.yaw, s.size[0] / 2, s.size[1] / 2))
    for ob in world.obstacles.values():
        p = ob.pose
        out.append(Rect(ob.id, p.position[0], p.position[1], p.yaw, ob.size[0] / 2, ob.size[1] / 2))
    return out


def world_map(world: World, robots: Mapping[str, tuple[float, float]] | None = None) -> FloorMap:
    """The floor map of a world: its static layout, plus the footprints (length, width) [m] of
    ``robots`` (by robot id) at their believed poses."""
    rects = static_rects(world)
    for rid, size in sorted((robots or {}).items()):
        rects.append(Rect.of_base(rid, world.robot(rid).pose, size))
    return FloorMap((float(world.floor[0]), float(world.floor[1])), tuple(rects))


@dataclass(frozen=True)
class Regions:
    """Connected regions of the floor where the centre of a disc of ``radius`` [m] can go:
    ``labels`` (nx, ny) of the grid cells, 0 where the disc does not fit."""

    labels: NDArray[np.int32]
    radius: float

    def at(self, xy: Sequence[float] | Points) -> int:
        """The region of a point (0: none; the disc does not fit there or it is off the floor)."""
        i, j = int(xy[0] // GRID), int(xy[1] // GRID)
        if 0 <= i < self.labels.shape[0] and 0 <= j < self.labels.shape[1]:
            return int(self.labels[i, j])
        return 0


def regions(fmap: FloorMap, radius: float) -> Regions:
    """The connected regions (4-connected grid cells of side ``GRID``) of a disc of ``radius``."""
    return label(clearance_grid(fmap) >= radius, radius)


def label(free: NDArray[np.bool_], radius: float) -> Regions:
    """The connected regions of the cells ``free`` (nx, ny) for a disc of ``radius`` [m]."""
    labels, _ = ndimage.label(free)  # the default structure: 4-connected
    return Regions(labels.astype(np.int32), radius)


@functools.lru_cache(maxsize=16)
def clearance_grid(fmap: FloorMap) -> NDArray[np.float64]:
    """:meth:`FloorMap.clearance` at the centre of every grid cell (nx, ny) of the floor
    (cached per map: a layout's is shared by every parking check on it; read-only)."""
    out = fmap.clearance(grid_centres(fmap.size)).reshape(_cells(fmap.size))
    out.setflags(write=False)
    return out


def rect_grid(rect: Rect, size: tuple[float, float]) -> NDArray[np.float64]:
    """:meth:`Rect.distance` at the centre of every grid cell (nx, ny) of a floor of ``size``."""
    return rect.distance(grid_centres(size)).reshape(_cells(size))


def rect_clear(rect: Rect, size: tuple[float, float], wide: float) -> NDArray[np.bool_]:
    """``rect_grid(rect, size) >= wide``: the grid cells (nx, ny) of a floor of ``size`` where a
    disc of radius ``wide`` [m] fits beside ``rect``, the distances computed only near it
    (farther cells are clear)."""
    shape = _cells(size)
    cells = grid_centres(size).reshape(*shape, 2)
    out = np.ones(shape, dtype=bool)
    reach = math.hypot(rect.hx, rect.hy) + wide + RECT_CUSHION
    i0, i1 = _span(rect.x, reach, shape[0])
    j0, j1 = _span(rect.y, reach, shape[1])
    if i0 < i1 and j0 < j1:
        near = cells[i0:i1, j0:j1].reshape(-1, 2)
        out[i0:i1, j0:j1] = (rect.distance(near) >= wide).reshape(i1 - i0, j1 - j0)
    return out


def _span(centre: float, reach: float, n: int) -> tuple[int, int]:
    """The cell indices [i0, i1) of ``n`` whose centres may lie within ``reach`` [m] of
    ``centre``."""
    lo = max(0, math.floor((centre - reach) / GRID))
    return lo, min(n, math.ceil((centre + reach) / GRID) + 1)


def _cells(size: tuple[float, float]) -> tuple[int, int]:
    return int(size[0] / GRID), int(size[1] / GRID)


@functools.lru_cache(maxsize=4)
def grid_centres(size: tuple[float, float]) -> Points:
    """The centres (nx * ny, 2) [m] of the grid cells of a floor of ``size`` (read-only)."""
    nx_, ny_ = _cells(size)
    gx, gy = np.meshgrid(
        (np.arange(nx_) + 0.5) * GRID, (np.arange(ny_) + 0.5) * GRID, indexing="ij"
    )
    out = np.stack([gx.ravel(), gy.ravel()], axis=1)
    out.setflags(write=False)
    return out


def first_in_region(
    fmap: FloorMap,
    regions: Regions,
    pose: Pose,
    sign: float,
    half: float,
    start: float = 0.0,
) -> list[tuple[float, float]]:
    """The first point along ``sign`` * heading from ``pose``, ``start`` [m] on, that lies in a
    region, before the way gets narrower than ``half`` [m] on ``fmap`` (a body of that half width
    passes): e.g. where a docked robot can turn after backing out; [] when there is none."""
    for p in _passable(fmap, pose, sign, half, start):
        if regions.at(p):
            return [(float(p[0]), float(p[1]))]
    return []


@functools.lru_cache(maxsize=4096)
def _passable(
    fmap: FloorMap, pose: Pose, sign: float, half: float, start: float
) -> tuple[Points, ...]:
    """The points every 0.1 m along ``sign`` * heading from ``pose``, ``start`` [m] on, up to
    3 m, before the way gets narrower than ``half`` [m] (cached: the same for every view of the
    floor's regions)."""
    pts = [(pose @ Pose((sign * float(d), 0.0, 0.0))).t[:2] for d in np.arange(start, 3.0, 0.1)]
    if not pts:
        return ()
    narrow = np.nonzero(fmap.clearance(np.stack(pts)) < half)[0]
    return tuple(pts[: int(narrow[0]) if len(narrow) else len(pts)])


DOCKED = 0.6  # [m] behind a station point: about where a docked base's centre stands


def way_in(
    fmap: FloorMap, regions: Regions, station: Pose, half: float
) -> list[tuple[float, float]]:
    """Where a robot comes from to dock at a station: the first point of a region behind the
    docked base (see :func:`first_in_region`)."""
    return first_in_region(fmap, regions, station, -1.0, half, start=DOCKED)


def way_out(fmap: FloorMap, regions: Regions, base: Pose, half: float) -> list[tuple[float, float]]:
    """Where a robot standing at ``base`` can turn: there, or after backing out, or after
    driving forward out (see :func:`first_in_region`)."""
    return first_in_region(fmap, regions, base, -1.0, half) or first_in_region(
        fmap, regions, base, 1.0, half
    )
