"""Route estimates for planning: how long a base takes to drive between two floor poses.

The same map and route planner as navigation (:mod:`robots.sim.base.map`), on the world's static
layout only (tables and obstacles; no physics, no other robots), and the same leg structure: a
departure leg backed out of a docked pose, the route, and a straight final approach along the
goal heading. The time follows the driver: each straight piece at the forward cap with the
acceleration limit (a trapezoid), an in-place turn at every bend sharper than the pure-pursuit
turn-in-place threshold (both bases turn in place there; a differential base also turns onto
the final approach leg), and a fixed settling overhead. No MuJoCo here.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from domain.pose import Pose
from domain.world import World
from robots.profiles import BaseLimits, SimProfile
from robots.sim.base import map as nav_map
from skills.floor import world_map

APPROACH = 0.4  # [m] minimum final approach leg (robots.sim.base.navigation.NavConfig.approach)
MARGIN = 0.05  # [m] clearance over the footprint radius (NavConfig.margin)
TURN_IN_PLACE = 0.6  # [rad] bend at which the driver stops and turns (drive.TURN_START)


@dataclass(frozen=True)
class RouteEstimate:
    """length: metres driven; turn: radians turned in place; time_s: estimated seconds."""

    length: float
    turn: float
    time_s: float


def straight_time(length: float, lim: BaseLimits) -> float:
    """Seconds [s] to drive ``length`` [m] from rest to rest: a trapezoid with the forward cap
    and the acceleration limit (a triangle when it never reaches the cap)."""
    v, a = lim.forward, lim.accel
    if length <= v * v / a:
        return 2.0 * math.sqrt(max(length, 0.0) / a)
    return length / v + v / a


def turn_time(angle: float, lim: BaseLimits) -> float:
    """Seconds [s] to turn ``angle`` [rad] in place at the yaw cap with its acceleration."""
    w, a = lim.yaw_rate, lim.yaw_accel
    angle = abs(angle)
    if angle <= w * w / a:
        return 2.0 * math.sqrt(angle / a)
    return angle / w + w / a


def _heading(a: np.ndarray, b: np.ndarray) -> float:
    return math.atan2(float(b[1] - a[1]), float(b[0] - a[0]))


def _bend(h0: float, h1: float) -> float:
    return abs(math.remainder(h1 - h0, 2 * math.pi))


def _pieces(fmap: nav_map.FloorMap, profile: SimProfile, start: Pose, goal: Pose) -> list[Pose]:
    """Floor poses the driver passes through: start, departure, route vertices, pre-approach,
    goal (the heading of each is the one it arrives with)."""
    radius = profile.footprint_radius + MARGIN
    fp = profile.footprint
    here = fmap.clearance(start.t[None, :2])[0] >= radius
    out = None if here else nav_map.departure(fmap, start, radius, fp)
    depart = start if out is None else out.pose
    pre = nav_map.leg_point(fmap, goal, -1.0, radius, fp, APPROACH)
    route = nav_map.plan_route(fmap, depart, pre or goal, radius) or [
        depart.t[:2],
        (pre or goal).t[:2],
    ]
    pts = [start.t[:2], *([depart.t[:2]] if depart is not start else []), *route[1:]]
    if pre is not None:
        pts.append(goal.t[:2])
    poses = [start]
    for k in range(1, len(pts)):
        reverse = k == 1 and out is not None and out.sign < 0
        h = _heading(pts[k - 1], pts[k]) + (math.pi if reverse else 0.0)
        poses.append(Pose.from_xyz_yaw(float(pts[k][0]), float(pts[k][1]), 0.0, h))
    poses.append(goal)  # the final heading
    return poses


_CACHE: dict[tuple[object, ...], RouteEstimate] = {}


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
    tables = tuple(
        sorted((s.id, _key(world.surface_pose(s.id)), s.size) for s in world.surfaces.values())
    )
    obstacles = tuple(sorted((o.id, _key(o.pose), o.size) for o in world.obstacles.values()))
    return (tuple(world.floor), tables, obstacles)


def _estimate(world: World, profile: SimProfile, start: Pose, goal: Pose) -> RouteEstimate:
    poses = _pieces(world_map(world), profile, start, goal)
    lim, length, turn, t = profile.base_limits, 0.0, 0.0, 0.0
    for a, b in itertools.pairwise(poses):
        seg = float(np.linalg.norm(b.t[:2] - a.t[:2]))
        bend = _bend(a.yaw, b.yaw)
        if seg >= 1e-6:
            length += seg
            t += straight_time(seg, lim)
        if bend > TURN_IN_PLACE or (seg < 1e-6 and bend > 0.01):
            turn += bend
            t += turn_time(bend, lim)
    return RouteEstimate(length, turn, t)
