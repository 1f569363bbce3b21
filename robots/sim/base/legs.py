"""The legs a base drives, and the one leg planner of navigation and the route estimates.

A route on the floor map (:mod:`robots.sim.base.map`) becomes legs: a departure leg backed (or
driven) out of a start pose without room to turn, the route split at every bend sharper than the
driver's turn-in-place threshold (the base stops on such a vertex and turns there, instead of
cutting the corner towards what the route bends round), and a straight final leg along the goal
heading (docking) where there is room for one. :func:`plan` is used by the navigation
(:mod:`robots.sim.base.navigation`, on the map of the scene with the other robots on it) and by
the route estimates (:mod:`robots.sim.base.routes`, on the layout alone). No MuJoCo here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.sim.base import map as nav_map
from robots.sim.base.speed import TURN_START
from skills.floor import FloorMap

APPROACH = 0.4  # [m] minimum length of the final straight approach leg
MARGIN = 0.05  # [m] clearance over the radius the base sweeps turning in place
GRID = 0.1  # [m] resolution of the route graph


def heading_to(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Heading [rad] of the direction from point a to point b."""
    return math.atan2(float(b[1] - a[1]), float(b[0] - a[0]))


@dataclass(frozen=True)
class Leg:
    """A polyline ``points`` (k, 2) [m] driven forwards (sign +1) or in reverse (-1).

    final: the precise last leg onto the goal; stop: it ends at a sharp bend, where the base
    stops (within ``speed.END_TOL_STOP``) to turn in place; depart: the leg out of a start pose,
    which may begin in contact with what the base stopped against (it drives away from it)."""

    points: NDArray[np.float64]
    sign: float
    final: bool
    stop: bool = False
    depart: bool = False

    @cached_property
    def lengths(self) -> NDArray[np.float64]:
        """Cumulative arc length [m] at each vertex, (k,)."""
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(seg)])

    @property
    def length(self) -> float:
        """Length [m] of the whole leg."""
        return float(self.lengths[-1])

    def heading(self, *, end: bool) -> float:
        """The base's heading [rad] along the first (``end`` False) or last segment."""
        a, b = (self.points[-2], self.points[-1]) if end else (self.points[0], self.points[1])
        return heading_to(a, b) + (math.pi if self.sign < 0 else 0.0)

    def at(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` [m]; beyond the end, along the last segment."""
        cum = self.lengths
        i = int(np.clip(np.searchsorted(cum, s) - 1, 0, len(cum) - 2))
        a, b = self.points[i], self.points[i + 1]
        seg = max(float(cum[i + 1] - cum[i]), 1e-9)
        return a + (b - a) * (s - cum[i]) / seg

    def pose(self, s: float) -> Pose:
        """The base pose at arc length ``s`` [m]: there, heading the way the base faces while
        it drives the leg (along it, or against it in reverse), from the 5 cm before ``s``."""
        q, p = self.at(s - 0.05), self.at(s)
        heading = heading_to(q, p) if self.sign > 0 else heading_to(p, q)
        return Pose.from_xyz_yaw(float(p[0]), float(p[1]), 0.0, heading)

    def project(self, p: NDArray[np.float64]) -> tuple[float, float]:
        """(arc length [m], signed cross-track error [m], left positive) of point p."""
        cum = self.lengths
        best = (math.inf, 0.0, 0.0)
        for i in range(len(self.points) - 1):
            a, b = self.points[i], self.points[i + 1]
            d = b - a
            n2 = max(float(d @ d), 1e-12)
            t = float(np.clip((p - a) @ d / n2, 0.0, 1.0))
            q = a + t * d
            dist = float(np.linalg.norm(p - q))
            if dist < best[0]:
                cross = float(d[0] * (p - a)[1] - d[1] * (p - a)[0]) / math.sqrt(n2)
                best = (dist, float(cum[i] + t * math.sqrt(n2)), cross)
        return best[1], best[2]


def length(legs: tuple[Leg, ...] | list[Leg]) -> float:
    """Total length [m] of ``legs``."""
    return sum(leg.length for leg in legs)


def route_legs(route: list[NDArray[np.float64]]) -> list[Leg]:
    """A route as forward legs, split at every bend sharper than the driver's turn-in-place
    threshold (``speed.TURN_START``); the legs that end at such a bend have ``stop`` set."""
    legs, first = [], 0
    for k in range(1, len(route) - 1):
        h0 = heading_to(route[k - 1], route[k])
        h1 = heading_to(route[k], route[k + 1])
        if abs(math.remainder(h1 - h0, 2 * math.pi)) > TURN_START:
            legs.append(Leg(np.array(route[first : k + 1]), 1.0, final=False, stop=True))
            first = k
    legs.append(Leg(np.array(route[first:]), 1.0, final=False))
    return legs


def final_legs(route: list[NDArray[np.float64]]) -> list[Leg]:
    """A route ending at the goal: its last segment is the precise final leg."""
    if len(route) == 2:
        return [Leg(np.array(route), 1.0, final=True)]
    return [*route_legs(route[:-1]), Leg(np.array(route[-2:]), 1.0, final=True)]


class LegStatus(Enum):
    """Whether legs were found, and if not, where the way is missing."""

    FOUND = "found"
    NO_ROOM_AT_START = "no room to turn, back out or drive out of the start pose"
    NO_ROOM_AT_GOAL = "no room to reach the goal"
    NO_ROUTE = "no free route on the floor map"


@dataclass(frozen=True)
class LegPlan:
    """The legs from a start to a goal pose (``status`` FOUND), or why there are none;
    ``near``: the name of the thing nearest to the start or goal that has no room."""

    status: LegStatus
    legs: tuple[Leg, ...] = ()
    near: str = ""

    @property
    def ok(self) -> bool:
        return self.status is LegStatus.FOUND

    @property
    def length(self) -> float:
        """Total length [m] of the legs."""
        return length(self.legs)

    @property
    def detail(self) -> str:
        """Why there are no legs, in words ("" when there are)."""
        if self.ok:
            return ""
        if self.near:
            return f"{self.status.value} (near {self.near!r})"
        return self.status.value


def plan(
    fmap: FloorMap,
    start: Pose,
    goal: Pose,
    radius: float,
    footprint: tuple[float, float],
    *,
    approach: float = APPROACH,
    grid: float = GRID,
    assume_straight: bool = False,
) -> LegPlan:
    """The legs from ``start`` to ``goal`` (floor poses) on ``fmap`` for a base whose turning
    sweeps ``radius`` [m] (margin included) and whose ``footprint`` is (length, width) [m]. The
    goal is approached straight along its heading (at least ``approach`` [m]) where there is room
    for it (docking); a goal in the open may be reached along the route and then turned to.

    assume_straight: where there is no way (no room at the start or the goal, no free route),
    assume the straight one rather than report it: a duration estimate on a layout, never a
    drive."""
    here = fmap.clearance(start.t[None, :2])[0] >= radius
    beyond = max(radius - MARGIN - math.hypot(*footprint) / 2, 0.0)  # the arm, turning
    out = None if here else nav_map.departure(fmap, start, radius, footprint, beyond)
    if not here and out is None and not assume_straight:
        near = fmap.nearest(start.t[None, :2])[0]
        return LegPlan(LegStatus.NO_ROOM_AT_START, near=near)
    depart = start if out is None else out.pose
    pre = nav_map.leg_point(fmap, goal, -1.0, radius, footprint, approach)
    if pre is None and fmap.clearance(goal.t[None, :2])[0] < radius and not assume_straight:
        near = fmap.nearest(goal.t[None, :2])[0]
        return LegPlan(LegStatus.NO_ROOM_AT_GOAL, near=near)
    route = nav_map.plan_route(fmap, depart, goal if pre is None else pre, radius, grid)
    if route is None:
        if not assume_straight:
            return LegPlan(LegStatus.NO_ROUTE)
        route = [depart.t[:2], (goal if pre is None else pre).t[:2]]
    legs = [] if out is None else [_departure(start, out)]
    route = _distinct(route)
    if pre is not None:
        if len(route) >= 2:
            legs += route_legs(route)
        legs.append(Leg(np.array([pre.t[:2], goal.t[:2]]), 1.0, final=True))
    elif len(route) >= 2:
        legs += final_legs(route)
    return LegPlan(LegStatus.FOUND, tuple(legs))


def _departure(start: Pose, out: nav_map.Departure) -> Leg:
    points = np.array([start.t[:2], out.pose.t[:2]])
    return Leg(points, out.sign, final=False, depart=True)


def _distinct(route: list[NDArray[np.float64]]) -> list[NDArray[np.float64]]:
    """The route without repeated points (a route from a point to itself is one point)."""
    return [p for k, p in enumerate(route) if k == 0 or np.linalg.norm(p - route[k - 1]) > 1e-6]
