"""Base navigation in the simulation: plan a route on the floor map, then drive it.

``navigate(scene, robot_id, goal)`` plans with :mod:`robots.sim.base.map` (networkx grid, departure
and approach legs along the start and goal headings) and follows the legs with pure pursuit,
stepping the physics. A differential base (Little Helper) is only ever commanded a forward speed
along its heading and a yaw rate: it turns in place where needed and never moves sideways. A
holonomic base (PR2) also corrects its cross-track error sideways within its sideways cap and
settles on the goal with a full planar P controller. The world-frame base velocity servos are
re-commanded from the current heading at every physics step.

Another robot seen in the way ahead, or driving so that it will be there when this one is (its
velocity held over the next seconds; robots give way by id, :func:`obstacles.crossing`): the base
stops and waits (at most ``wait_s``). When the way ahead is free again (the other robot crossed
it, or drove on) it drives on along the same route; when the other robot stands still in the way
(``still_s``), a new route is planned round it where it stands. Routes are planned round the
other robots where they stand and where those that are driving are going (their goals'
footprints; without such a way, round where they stand only). On the way, once the others have
moved, it plans again and takes a way much shorter than what is left (``SHORTER_M``,
``SHORTER``; at most ``shortcuts`` times): a route round a robot that stood in the way and has
left since is a detour.

Ends with ARRIVED (within ``pos_tol`` and ``yaw_tol``), NO_PATH, BLOCKED (something not on the
map is in the way, the base touches something, or it stops making progress) or TIMEOUT.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from domain.world.pose import Pose
from robots.sim.base import map as nav_map
from robots.sim.base.drive import (
    CROSS_MARGIN,
    WATCH_EVERY,
    WATCH_MARGIN,
    Blocked,
    Driver,
    Interrupted,
    Leg,
    Shortcut,
    TimedOut,
    timed_way,
)
from robots.sim.base.obstacles import (
    crossing,
    first_in_way,
    floor_map,
    goal_rects,
    heading_for,
    heading_to,
)
from robots.sim.base.speed import TURN_START
from robots.sim.world.scene import Scene
from skills.primitives import NavigationResult, NavStatus

log = logging.getLogger(__name__)
MOVED_M = 0.5  # [m] the others moved this much since the last look for a shorter way
SHORTER_M = 1.5  # [m] a shorter way is taken on the way when it saves this much ...
SHORTER = 0.8  # ... and is at most this fraction of what is left of the route

StepHook = Callable[[mujoco.MjModel, mujoco.MjData], None]


@dataclass(frozen=True)
class NavConfig:
    """Navigation tuning. Distances [m], angles [rad], times [s]."""

    pos_tol: float = 0.02
    yaw_tol: float = math.radians(2.0)
    margin: float = 0.05  # extra clearance over the circumscribed radius on the graph
    approach: float = 0.4  # minimum length of the final straight approach leg
    grid: float = 0.1  # grid resolution
    retries: int = 2  # re-approaches of a differential base that arrived off the line
    wait_s: float = 10.0  # longest wait for another robot in the way, per encounter
    still_s: float = 1.0  # a robot in the way that stands this long is driven round
    clear_ahead: float = 2.5  # [m] of the way ahead that must be free to drive on
    waits: int = 4  # encounters where the way ahead cleared and the route went on, at most
    reroutes: int = 2  # new routes around robots that stay in the way
    shortcuts: int = 4  # shorter ways taken on the way (others moved off the direct one), at most


def _floor(p: Pose) -> Pose:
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


def route_legs(route: list[np.ndarray]) -> list[Leg]:
    """A route as forward legs, split at every bend sharper than the driver's turn-in-place
    threshold: the base stops on such a vertex (a grid cell with room to turn) and turns there,
    instead of cutting the corner towards what the route bends round."""
    legs, first = [], 0
    for k in range(1, len(route) - 1):
        h0 = heading_to(route[k - 1], route[k])
        h1 = heading_to(route[k], route[k + 1])
        if abs(math.remainder(h1 - h0, 2 * math.pi)) > TURN_START:
            legs.append(Leg(np.array(route[first : k + 1]), 1.0, final=False, stop=True))
            first = k
    legs.append(Leg(np.array(route[first:]), 1.0, final=False))
    return legs


def _final_legs(route: list[np.ndarray]) -> list[Leg]:
    """A route ending at the goal: its last segment is the precise final leg."""
    if len(route) == 2:
        return [Leg(np.array(route), 1.0, final=True)]
    return [*route_legs(route[:-1]), Leg(np.array(route[-2:]), 1.0, final=True)]


def plan_legs(
    scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig
) -> list[Leg] | NavigationResult:
    """The legs to drive from the robot's current pose to ``goal``, or a NO_PATH result: round
    the other robots where they stand and where they are driving to, else (no such way) round
    them where they stand only."""
    if goal_rects(scene, robot_id):
        legs = _plan_legs(scene, robot_id, goal, cfg, goals=True)
        if not isinstance(legs, NavigationResult):
            return legs
    return _plan_legs(scene, robot_id, goal, cfg, goals=False)


def _plan_legs(
    scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig, *, goals: bool
) -> list[Leg] | NavigationResult:
    """The goal is approached straight along its heading when there is room for it (docking);
    a goal in the open may also be reached along the route and then turned to."""
    fmap = floor_map(scene, robot_id, goals=goals)
    start = scene.base_pose(robot_id)
    radius = sweep_radius(scene, robot_id) + cfg.margin
    fp = scene.robot(robot_id).profile.footprint
    here = fmap.clearance(start.t[None, :2])[0] >= radius
    out = None if here else nav_map.departure(fmap, start, radius, fp)
    if not here and out is None:
        near = fmap.nearest(start.t[None, :2])[0]
        return NavigationResult(
            NavStatus.NO_PATH,
            detail=f"no room to turn, back out or drive out of the start pose (near {near!r})",
            in_way=_robots(scene, near),
            boxed_in=True,
        )
    depart = start if out is None else out.pose
    pre = nav_map.leg_point(fmap, goal, -1.0, radius, fp, cfg.approach)
    if pre is None and fmap.clearance(goal.t[None, :2])[0] < radius:
        near = fmap.nearest(goal.t[None, :2])[0]
        return NavigationResult(
            NavStatus.NO_PATH,
            detail=f"no room to reach the goal (near {near!r})",
            in_way=_robots(scene, near),
        )
    route = nav_map.plan_route(fmap, depart, goal if pre is None else pre, radius, cfg.grid)
    if route is None:
        return NavigationResult(NavStatus.NO_PATH, detail="no free route on the floor map")
    legs = []
    if out is not None:
        points = np.array([start.t[:2], depart.t[:2]])
        legs.append(Leg(points, out.sign, final=False, depart=True))
    if pre is None:
        return [*legs, *_final_legs(route)]
    legs += route_legs(route)
    legs.append(Leg(np.array([pre.t[:2], goal.t[:2]]), 1.0, final=True))
    return legs


def _shortcuts(
    scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig
) -> Callable[[Driver], list[Leg] | None]:
    """The driver's look for a shorter way (:attr:`Driver.shortcut`): once the other robots
    moved ``MOVED_M`` since the last look, plan again from here; the new legs when they are
    shorter than what is left of the route by ``SHORTER_M`` and by the factor ``SHORTER``. A
    route planned round a robot that stood in the way and has left since is a detour."""
    seen = _others_at(scene, robot_id)

    def look(drv: Driver) -> list[Leg] | None:
        nonlocal seen
        now = _others_at(scene, robot_id)
        if all(now[r].distance(seen[r]) < MOVED_M for r in now):
            return None
        seen = now
        legs = plan_legs(scene, robot_id, goal, cfg)
        if isinstance(legs, NavigationResult):
            return None
        k, s = drv.leg_s
        left = _length(drv.route[k:]) - s
        new = _length(legs)
        if new >= min(left - SHORTER_M, SHORTER * left):
            return None
        log.info("navigate %s: a shorter way is free (%.1f m, not %.1f m)", robot_id, new, left)
        return legs

    return look


def _others_at(scene: Scene, me: str) -> dict[str, Pose]:
    return {r: scene.base_pose(r) for r in scene.robots if r != me}


def _length(legs: list[Leg]) -> float:
    return sum(float(leg.lengths[-1]) for leg in legs)


def _errors(scene: Scene, robot_id: str, goal: Pose) -> tuple[float, float]:
    here = scene.base_pose(robot_id)
    dyaw = math.remainder(here.yaw - goal.yaw, 2 * math.pi)
    return math.dist(here.position[:2], goal.position[:2]), abs(dyaw)


def _drive(drv: Driver, legs: list[Leg], goal: Pose, cfg: NavConfig) -> None:
    """Drive the legs and settle; a differential base that stopped beside the goal backs up
    along the goal heading (where that is free) and approaches again. A Blocked exception
    carries the legs still to drive (``remaining``), the interrupted one first."""
    drv.route = legs
    for k, leg in enumerate(legs):
        drv.leg_s = (k, 0.0)
        try:
            drv.follow(leg)
        except Blocked as exc:
            exc.remaining = legs[k:]
            raise
    drv.settle(goal, cfg.pos_tol * 0.25)
    for _ in range(cfg.retries if not drv.holonomic else 0):
        pos_err = math.dist(drv.pose().position[:2], goal.position[:2])
        if pos_err <= cfg.pos_tol * 0.5:
            break
        back = nav_map.along(goal, -cfg.approach)
        fmap = floor_map(drv.scene, drv.h.robot_id)
        if not nav_map.leg_is_free(fmap, goal, back, drv.h.profile.footprint, margin=0.02):
            break
        drv.follow(Leg(np.array([drv.pose().t[:2], back.t[:2]]), -1.0, final=False))
        drv.follow(Leg(np.array([back.t[:2], goal.t[:2]]), 1.0, final=True))
        drv.settle(goal, cfg.pos_tol * 0.25)


def _way_ahead(drv: Driver, legs: list[Leg], ahead: float, step: float = 0.15) -> list[Pose]:
    """Base poses along ``legs`` from where the robot is, over ``ahead`` [m] of them."""
    here = drv.pose()
    poses, left = [here], ahead
    for k, leg in enumerate(legs):
        a = leg.project(here.t[:2])[0] if k == 0 else 0.0
        total = float(leg.lengths[-1])
        while left > 0.0 and a < total:
            a, left = min(a + step, total), left - step
            poses.append(leg.pose(a))
        if left <= 0.0:
            break
    return poses


def _wait_for(drv: Driver, other: str, legs: list[Leg], cfg: NavConfig) -> bool:
    """Stand still while robot ``other`` is in the way ahead on ``legs``, at most
    ``cfg.wait_s`` [s]. True once the way ahead (``cfg.clear_ahead``) is free (a robot that
    crossed it or drove on): the route goes on; False when ``other`` stood still for
    ``cfg.still_s`` (it stays: a route round it is needed) or the wait ran out."""
    scene = drv.scene
    t_end = scene.time + cfg.wait_s
    still_since, there = scene.time, scene.base_pose(other)
    log.info("navigate %s: waiting for %s", drv.h.robot_id, other)
    while scene.time < t_end:
        drv.drive(0.0, 0.0, 0.0)
        if drv.ticks % WATCH_EVERY:
            continue
        now = scene.base_pose(other)
        turned = abs(math.remainder(now.yaw - there.yaw, 2 * math.pi))
        if now.distance(there) > 0.02 or turned > 0.02:
            still_since, there = scene.time, now
        way = _way_ahead(drv, legs, cfg.clear_ahead)
        if first_in_way(scene, drv.h.robot_id, way, WATCH_MARGIN) is None and not _crossed(
            drv, legs
        ):
            return True
        if scene.time - still_since >= cfg.still_s:
            return False
    return False


def _crossed(drv: Driver, legs: list[Leg]) -> bool:
    """Whether another robot is about to cross the way ahead if it drove on now."""
    if not legs or legs[0].depart:
        return False
    s = legs[0].project(drv.pose().t[:2])[0]
    timed = timed_way(legs, s, drv.speed_ahead())
    return crossing(drv.scene, drv.h.robot_id, timed, CROSS_MARGIN) is not None


def _wait_for_a_way(
    drv: Driver, goal: Pose, cfg: NavConfig, no_way: NavigationResult
) -> list[Leg] | NavigationResult:
    """When no route is free and another robot is on the move (leaving the station this one
    drives to, say), stand still and plan again each second while it moves, at most
    ``cfg.wait_s`` [s]; the legs once a way opens, else the last NO_PATH result (at once when
    no other robot moves: waiting would not help)."""
    scene, me = drv.scene, drv.h.robot_id
    t_end = scene.time + cfg.wait_s
    try:
        while scene.time < t_end and _others_moving(scene, me):
            t_next = scene.time + 1.0
            log.info("navigate %s: no way yet (%s); waiting", me, no_way.detail)
            while scene.time < t_next:
                drv.drive(0.0, 0.0, 0.0)
            again = plan_legs(scene, me, goal, cfg)
            if not isinstance(again, NavigationResult):
                return again
            no_way = again
    except Interrupted as exc:
        return NavigationResult(NavStatus.STOPPED, detail=str(exc))
    except (Blocked, TimedOut) as exc:  # touched while standing, or the budget ran out
        return replace(
            no_way,
            detail=f"{no_way.detail}; {exc}",
            in_way=(*no_way.in_way, *_robots(scene, exc)),
        )
    finally:
        drv.stop()
    return no_way


def _others_moving(scene: Scene, me: str, speed: float = 0.05, turn: float = 0.1) -> bool:
    """Whether a robot other than ``me`` drives (base faster than ``speed`` [m/s]) or turns
    (faster than ``turn`` [rad/s])."""
    for r in scene.robots:
        if r == me:
            continue
        vx, vy, wz = (float(v) for v in scene.data.qvel[scene.robot(r).base_dof])
        if math.hypot(vx, vy) > speed or abs(wz) > turn:
            return True
    return False


def navigate(
    scene: Scene,
    robot_id: str,
    goal: Pose,
    *,
    timeout_s: float = 60.0,
    on_step: StepHook | None = None,
    config: NavConfig | None = None,
    until: Callable[[], bool] | None = None,
) -> NavigationResult:
    """Drive ``robot_id``'s base to the floor pose ``goal`` (world), stepping the physics.

    timeout_s: simulated time budget [s]; on_step: called after every physics step (video);
    until: checked every control period, the base brakes and stops (STOPPED) once it is true.
    """
    cfg = config or NavConfig()
    goal = _floor(goal)
    pos_err, yaw_err = _errors(scene, robot_id, goal)
    if pos_err <= cfg.pos_tol and yaw_err <= cfg.yaw_tol:
        return NavigationResult(NavStatus.ARRIVED, pos_err, yaw_err, "already there")
    with heading_for(scene, robot_id, goal):  # the others plan round where it is going
        return _navigate(
            scene,
            robot_id,
            goal,
            Driver(scene, scene.robot(robot_id), scene.time + timeout_s, on_step, until),
            cfg,
        )


def _navigate(
    scene: Scene, robot_id: str, goal: Pose, drv: Driver, cfg: NavConfig
) -> NavigationResult:
    plan = plan_legs(scene, robot_id, goal, cfg)
    if isinstance(plan, NavigationResult):
        plan = _wait_for_a_way(drv, goal, cfg, plan)
    if isinstance(plan, NavigationResult):
        log.info("navigate %s: %s (%s)", robot_id, plan.status.value, plan.detail)
        return plan
    status, detail = NavStatus.ARRIVED, ""
    in_way: tuple[str, ...] = ()  # the robots the detail names (see NavigationResult)
    boxed_in = False
    waits, reroutes, shortcuts = 0, 0, 0
    drv.shortcut = _shortcuts(scene, robot_id, goal, cfg)
    try:
        while True:
            try:
                _drive(drv, plan, goal, cfg)
                status = NavStatus.ARRIVED
                break
            except Shortcut as exc:
                plan, shortcuts = exc.legs, shortcuts + 1
                if shortcuts == cfg.shortcuts:
                    drv.shortcut = None
            except Blocked as exc:
                status, detail, in_way = NavStatus.BLOCKED, str(exc), _robots(scene, exc)
                if exc.thing not in scene.robots:
                    break
                drv.stop()
                if waits < cfg.waits and _wait_for(drv, exc.thing, exc.remaining, cfg):
                    waits += 1  # the way ahead is free again: on along the same route
                    plan = exc.remaining
                    continue
                if reroutes == cfg.reroutes:
                    break
                reroutes += 1
                again = plan_legs(scene, robot_id, goal, cfg)  # around it, where it stands
                if isinstance(again, NavigationResult):
                    status, detail = again.status, f"{detail}; {again.detail}"
                    in_way, boxed_in = (*in_way, *again.in_way), again.boxed_in
                    break
                plan = again
    except Blocked as exc:  # touched something while waiting
        status, detail, in_way = NavStatus.BLOCKED, str(exc), _robots(scene, exc)
    except Interrupted as exc:
        status, detail, in_way = NavStatus.STOPPED, str(exc), ()
    except TimedOut as exc:
        status, detail, in_way = NavStatus.TIMEOUT, str(exc), ()
    finally:
        drv.stop()
    pos_err, yaw_err = _errors(scene, robot_id, goal)
    if status is NavStatus.ARRIVED and (pos_err > cfg.pos_tol or yaw_err > cfg.yaw_tol):
        status, in_way = NavStatus.TIMEOUT, ()
        detail = f"stopped {pos_err * 100:.1f} cm / {math.degrees(yaw_err):.1f} deg off the goal"
    log.info(
        "navigate %s: %s, %.1f mm, %.2f deg %s",
        robot_id,
        status.value,
        pos_err * 1000,
        math.degrees(yaw_err),
        detail,
    )
    return NavigationResult(status, pos_err, yaw_err, detail, in_way, boxed_in)


def _robots(scene: Scene, named: str | Blocked | TimedOut) -> tuple[str, ...]:
    """The robots (by id) a thing's name or a stop of the drive names: what was seen in the way
    or touched (see NavigationResult.in_way)."""
    if isinstance(named, str):
        return (named,) if named in scene.robots else ()
    if isinstance(named, Blocked):
        return tuple(n for n in dict.fromkeys((named.thing, named.touched)) if n in scene.robots)
    return ()
