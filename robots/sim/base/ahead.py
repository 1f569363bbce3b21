"""What navigation watches while it waits or drives: the way ahead on the legs, robots about to
cross it, and whether the other robots move (distances [m], speeds [m/s], rates [rad/s])."""

from __future__ import annotations

import math

from domain.world.pose import Pose
from robots.sim.base.drive import CROSS_MARGIN, Driver, timed_way
from robots.sim.base.legs import Leg
from robots.sim.base.obstacles import crossing
from robots.sim.world.scene import Scene


def way_ahead(drv: Driver, legs: list[Leg], ahead: float, step: float = 0.15) -> list[Pose]:
    """Base poses along ``legs`` from where the robot is, over ``ahead`` [m] of them, every
    ``step`` [m]."""
    here = drv.pose()
    poses, left = [here], ahead
    for k, leg in enumerate(legs):
        a = leg.project(here.t[:2])[0] if k == 0 else 0.0
        total = leg.length
        while left > 0.0 and a < total:
            a, left = min(a + step, total), left - step
            poses.append(leg.pose(a))
        if left <= 0.0:
            break
    return poses


def crossed(drv: Driver, legs: list[Leg]) -> bool:
    """Whether another robot is about to cross the way ahead on ``legs`` if it drove on now."""
    if not legs or legs[0].depart:
        return False
    s = legs[0].project(drv.pose().t[:2])[0]
    timed = timed_way(legs, s, drv.speed_ahead())
    return crossing(drv.scene, drv.h.robot_id, timed, CROSS_MARGIN) is not None


def others_moving(scene: Scene, me: str, speed: float = 0.05, turn: float = 0.1) -> bool:
    """Whether a robot other than ``me`` drives (base faster than ``speed`` [m/s]) or turns
    (faster than ``turn`` [rad/s])."""
    for r in scene.robots:
        if r == me:
            continue
        vx, vy, wz = (float(v) for v in scene.data.qvel[scene.robot(r).base_dof])
        if math.hypot(vx, vy) > speed or abs(wz) > turn:
            return True
    return False


def others_at(scene: Scene, me: str) -> dict[str, Pose]:
    """The base poses of the robots other than ``me``."""
    return {r: scene.base_pose(r) for r in scene.robots if r != me}


def moved(before: dict[str, Pose], now: dict[str, Pose], distance: float) -> bool:
    """Whether a robot moved at least ``distance`` [m] from ``before`` to ``now``."""
    return any(now[r].distance(before[r]) >= distance for r in now)


def still(before: Pose, now: Pose, distance: float = 0.02, turn: float = 0.02) -> bool:
    """Whether a base at ``before`` is at ``now`` still (within ``distance`` [m] and
    ``turn`` [rad])."""
    turned = abs(math.remainder(now.yaw - before.yaw, 2 * math.pi))
    return now.distance(before) <= distance and turned <= turn
