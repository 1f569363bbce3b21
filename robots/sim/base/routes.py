"""Route estimates for planning: how long a base takes to drive between two floor poses.

The same map and route planner as navigation (:mod:`robots.sim.base.map`), on the world's static
layout only (tables and obstacles; no physics, no other robots), with the robot's turning radius
(the arm in transport may reach beyond the footprint), and the same legs, from the same leg
planner (:func:`robots.sim.base.legs.plan`): a departure leg backed out of a docked pose, the
route split at every bend sharper than the turn-in-place threshold, and a straight final
approach along the goal heading. The time follows the driver's own laws
(:mod:`robots.sim.base.speed`): before a leg the base turns in place where the leg bends away
from its heading (a differential base also faces along the final leg first), each leg is driven
with the forward law until its end tolerance (braking and the slow proportional tail of the
docking leg included), and a differential base settles its heading on the goal. No MuJoCo here.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass

from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import SimProfile, get_profile
from robots.sim.base import legs, speed
from robots.sim.base.legs import MARGIN, Leg
from skills.floor import FloorMap, world_map


@dataclass(frozen=True)
class RouteEstimate:
    """length: metres driven; turn: radians turned in place; time_s: estimated seconds."""

    length: float
    turn: float
    time_s: float


def _bend(h0: float, h1: float) -> float:
    return abs(math.remainder(h1 - h0, 2 * math.pi))


def _legs(fmap: FloorMap, profile: SimProfile, start: Pose, goal: Pose) -> tuple[Leg, ...]:
    """The legs the driver follows from ``start`` to ``goal`` (the navigation's leg planner;
    where it finds no way, the straight one is assumed)."""
    radius = max(profile.footprint_radius, profile.skill.turn_radius) + MARGIN
    plan = legs.plan(fmap, start, goal, radius, profile.footprint, assume_straight=True)
    return plan.legs


def route_points(
    world: World, profile: SimProfile, start: Pose, goal: Pose
) -> list[tuple[float, float]]:
    """The floor points [m] the base passes from ``start`` to ``goal`` (the legs' corners), on
    the layout alone (no other robots); cached per layout, model and pose pair."""
    out: list[tuple[float, float]] = []
    for leg in _cached_legs(world, profile, start, goal):
        for x, y in leg.points:
            if not out or math.hypot(x - out[-1][0], y - out[-1][1]) > 1e-6:
                out.append((float(x), float(y)))
    return out


_CACHE: dict[tuple[object, ...], RouteEstimate] = {}
_LEGS: dict[tuple[object, ...], tuple[Leg, ...]] = {}


def _cached_legs(world: World, profile: SimProfile, start: Pose, goal: Pose) -> tuple[Leg, ...]:
    key = (_layout_key(world), profile.name, _key(start), _key(goal))
    if key not in _LEGS:
        _LEGS[key] = _legs(world_map(world), profile, start, goal)
    return _LEGS[key]


def estimate(world: World, profile: SimProfile, start: Pose, goal: Pose) -> RouteEstimate:
    """Length, in-place turning and time of a drive from ``start`` to ``goal`` (base poses);
    cached per layout, model and pose pair."""
    key = (_layout_key(world), profile.name, _key(start), _key(goal))
    if key not in _CACHE:
        _CACHE[key] = _estimate(world, profile, start, goal)
    return _CACHE[key]


def _key(p: Pose) -> tuple[float, float, float]:
    return (round(float(p.position[0]), 3), round(float(p.position[1]), 3), round(p.yaw, 3))


def _layout_key(world: World) -> tuple[object, ...]:
    """What the legs are planned on (:func:`skills.floor.world_map`): the floor, the tables
    (surfaces no robot carries: a platform moves with its robot and is no obstacle) and the
    obstacles. Kept per world while its floor, surfaces and obstacles are the same objects
    (entities are frozen: a world changes one by replacing it), so that the estimates of one
    plan compute it once."""
    seen = (world.floor, *world.surfaces.values(), *world.obstacles.values())
    hit = _LAYOUTS.get(id(world))
    if hit is not None and hit[0]() is world and _same(hit[1], seen):
        return hit[2]
    key, k = _compute_layout_key(world), id(world)
    _LAYOUTS[k] = (weakref.ref(world, lambda _: _LAYOUTS.pop(k, None)), seen, key)
    return key


_LAYOUTS: dict[int, tuple[weakref.ref[World], tuple[object, ...], tuple[object, ...]]] = {}


def _same(a: tuple[object, ...], b: tuple[object, ...]) -> bool:
    return len(a) == len(b) and all(x is y for x, y in zip(a, b, strict=True))


def _compute_layout_key(world: World) -> tuple[object, ...]:
    tables = tuple(
        sorted(
            (s.id, _key(s.origin), s.size) for s in world.surfaces.values() if s.carried_by is None
        )
    )
    obstacles = tuple(sorted((o.id, _key(o.pose), o.size) for o in world.obstacles.values()))
    return (tuple(world.floor), tables, obstacles)


def _estimate(world: World, profile: SimProfile, start: Pose, goal: Pose) -> RouteEstimate:
    return legs_time(profile, _cached_legs(world, profile, start, goal), start.yaw, goal.yaw)


def legs_time(
    profile: SimProfile,
    route: Sequence[Leg],
    heading: float,
    goal_yaw: float,
    driven: float = 0.0,
) -> RouteEstimate:
    """Length, in-place turning and time of driving ``route`` from rest at heading ``heading``
    [rad] onto a goal heading ``goal_yaw`` [rad], by the driver's laws (the module docstring);
    ``driven`` [m] of the first leg already behind the base (what is left of a route on the
    way: navigation compares it with a new route, :mod:`robots.sim.base.machine`)."""
    lim, holonomic = profile.base_limits, profile.holonomic
    length, turn, t = 0.0, 0.0, 0.0
    for k, leg in enumerate(route):
        bend = _bend(heading, leg.heading(end=False)) if not (k == 0 and driven > 0) else 0.0
        if leg.final and not holonomic:  # faces along the docking leg first
            tol = speed.ALIGN_TOL
        else:
            tol = speed.TURN_STOP if bend > speed.TURN_START else math.inf
        if bend >= tol:
            turn += bend
            t += speed.turn_time(bend, tol, lim)
        end_tol = (
            speed.END_TOL_FINAL if leg.final else speed.END_TOL_STOP if leg.stop else speed.END_TOL
        )
        rest = max(leg.length - (driven if k == 0 else 0.0), 0.0)
        length += rest
        t += speed.leg_time(rest, end_tol, leg.final, lim)
        heading = leg.heading(end=True)
    if not holonomic:  # settles its heading on the goal, from within the alignment at least
        bend = max(_bend(heading, goal_yaw), speed.ALIGN_TOL)
        turn += bend
        t += speed.turn_time(bend, speed.SETTLE_YAW_TOL, lim)
    return RouteEstimate(length, turn, t)


class MapRoutes:
    """The route model planning is handed (:class:`skills.durations.RouteModel`): each robot's
    drives timed by :func:`estimate` and traced by :func:`route_points`, with its profile."""

    def drive_s(self, world: World, robot: str, start: Pose, goal: Pose) -> float:
        """Seconds [s] the base of ``robot`` (a world id) drives from ``start`` to ``goal``."""
        return estimate(world, get_profile(world.robot(robot).model), start, goal).time_s

    def points(
        self, world: World, robot: str, start: Pose, goal: Pose
    ) -> list[tuple[float, float]]:
        """The floor points [m] the base of ``robot`` passes from ``start`` to ``goal``."""
        return route_points(world, get_profile(world.robot(robot).model), start, goal)
