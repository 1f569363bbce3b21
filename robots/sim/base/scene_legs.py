"""The legs navigation drives in a scene, and its tuning: the one leg planner
(:func:`robots.sim.base.legs.plan`) on the map of the scene, round the other robots where they
stand and where those that are driving are going (their goals' footprints; without such a way,
round where they stand only), with the radius the robot sweeps turning in place as it is now."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from domain.world.pose import Pose
from robots.sim.base import legs as leg_planner
from robots.sim.base import map as nav_map
from robots.sim.base.legs import Leg, LegPlan, LegStatus
from robots.sim.base.obstacles import floor_map, goal_rects, unmapped_rects
from robots.sim.base.phases import Limits
from robots.sim.world.scene import Scene
from skills.floor import FloorMap, Rect, world_map


@dataclass(frozen=True)
class NavConfig:
    """Navigation tuning. Distances [m], angles [rad], times [s]."""

    pos_tol: float = 0.02
    yaw_tol: float = math.radians(2.0)
    margin: float = leg_planner.MARGIN  # extra clearance over the swept radius on the graph
    approach: float = leg_planner.APPROACH  # minimum length of the final straight approach leg
    grid: float = leg_planner.GRID  # grid resolution
    retries: int = 2  # re-approaches of a differential base that arrived off the line
    wait_s: float = 10.0  # longest wait for another robot in the way, per encounter
    still_s: float = 1.0  # a robot in the way that stands this long is driven round
    clear_ahead: float = 2.5  # [m] of the way ahead that must be free to drive on
    waits: int = 4  # encounters where the way ahead cleared and the route went on, at most
    reroutes: int = 2  # new routes around robots that stay in the way
    shortcuts: int = 4  # shorter ways taken on the way (others moved off the direct one), at most
    sidesteps: int = 2  # ways round the way of a robot it gives way to, taken on the way, at most

    def limits(self, holonomic: bool) -> Limits:
        """The budget of one navigation (a holonomic base never re-approaches)."""
        retries = 0 if holonomic else self.retries
        return Limits(self.waits, self.reroutes, self.shortcuts, retries, self.sidesteps)


def floor_pose(p: Pose) -> Pose:
    """``p`` on the floor: its position in the plane and its heading."""
    return Pose.from_xyz_yaw(p.position[0], p.position[1], 0.0, p.yaw)


def sweep_radius(scene: Scene, robot_id: str) -> float:
    """Radius [m] of the circle the robot sweeps turning in place: its footprint's, or more when
    the arm (or head, or a held object's fingers) reaches further out (bounding spheres)."""
    h = scene.robot(robot_id)
    m, d = scene.model, scene.data
    inv = scene.base_pose(robot_id).inverse()
    out = h.profile.footprint_radius
    for g in (int(g) for g in h.geom_ids):
        if m.geom_contype[g] == 0 or int(m.geom_bodyid[g]) == h.base_body:
            continue
        local = inv.apply(d.geom_xpos[g])[:2]
        out = max(out, float(np.hypot(*local) + m.geom_rbound[g]))
    return out


def plan_legs(scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig) -> LegPlan:
    """The legs to drive from the robot's current pose to ``goal``: round the other robots
    where they stand and where they are driving to, else (no such way) round them where they
    stand only."""
    if goal_rects(scene, robot_id):
        plan = _plan_legs(scene, robot_id, goal, cfg, goals=True)
        if plan.ok:
            return plan
    plan = _plan_legs(scene, robot_id, goal, cfg, goals=False)
    if plan.status is LegStatus.NO_ROUTE:
        blocking = robots_across(scene, robot_id, goal, cfg)
        if blocking:
            return replace(plan, near=blocking[0])
    return plan


def legs_round(
    scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig, rects: list[Rect]
) -> LegPlan:
    """The legs to ``goal`` round the other robots where they stand and where they are driving
    to, and round ``rects`` too (another robot's way ahead, say)."""
    fmap = floor_map(scene, robot_id, goals=True)
    return _plan_on(FloorMap(fmap.size, (*fmap.rects, *rects)), scene, robot_id, goal, cfg)


def free_but_for(scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig, other: str) -> bool:
    """Whether there is a way to ``goal`` but for the robot ``other`` where it stands (round the
    others where they stand): ``other`` is what leaves no way."""
    fmap = floor_map(scene, robot_id)
    fmap = FloorMap(fmap.size, tuple(r for r in fmap.rects if r.name != other))
    return _plan_on(fmap, scene, robot_id, goal, cfg).ok


def robots_across(scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig) -> list[str]:
    """The other robots standing across the way to ``goal``: the route on the floor without any
    robot, and the robots within reach of the base's swept circle along it (nearest to its start
    first); none when there is no way even then."""
    others = [r for r in unmapped_rects(scene, robot_id) if r.name in scene.robots]
    if not others:
        return []
    route = _plan_on(world_map(scene.world), scene, robot_id, goal, cfg)  # no robot on it
    if not route.ok:
        return []
    radius = sweep_radius(scene, robot_id) + cfg.margin
    dense = np.array(
        [leg.at(s) for leg in route.legs for s in [*np.arange(0.0, leg.length, 0.1), leg.length]]
    )
    along = []
    for r in others:
        d = r.distance(dense)
        if float(d.min()) < radius:
            along.append((int(np.argmin(d)), r.name))
    return [name for _, name in sorted(along)]


def _plan_legs(scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig, *, goals: bool) -> LegPlan:
    return _plan_on(floor_map(scene, robot_id, goals=goals), scene, robot_id, goal, cfg)


def _plan_on(fmap: FloorMap, scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig) -> LegPlan:
    """The legs of ``robot_id`` from where it stands to ``goal`` on ``fmap``."""
    return leg_planner.plan(
        fmap,
        scene.base_pose(robot_id),
        goal,
        sweep_radius(scene, robot_id) + cfg.margin,
        scene.robot(robot_id).profile.footprint,
        approach=cfg.approach,
        grid=cfg.grid,
    )


def reapproach_legs(scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig) -> list[Leg]:
    """The legs of a new approach of a base that settled beside ``goal``: back along the goal
    heading (``cfg.approach`` [m]) in reverse, then onto the goal; none when it is on the goal
    (within half ``cfg.pos_tol``) or the way back is not free."""
    here = scene.base_pose(robot_id)
    if math.dist(here.position[:2], goal.position[:2]) <= cfg.pos_tol * 0.5:
        return []
    back = nav_map.along(goal, -cfg.approach)
    footprint = scene.robot(robot_id).profile.footprint
    if not nav_map.leg_is_free(floor_map(scene, robot_id), goal, back, footprint, margin=0.02):
        return []
    return [
        Leg(np.array([here.t[:2], back.t[:2]]), -1.0, final=False),
        Leg(np.array([back.t[:2], goal.t[:2]]), 1.0, final=True),
    ]
