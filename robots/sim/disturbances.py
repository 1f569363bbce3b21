"""Faults in the physics: what a person, a slipping grasp or a careless forklift does to the
scene. Objects are moved by an outside hand (their free joint is set, then physics settles
them); a grasp slips by the gripper losing its hold. Each function decides the change (a
:class:`~skills.faults.Change`) without making it, or returns None if it could not apply;
:func:`apply` makes it, once the fired fault is on record (and again on a resume)."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping
from typing import Any

import mujoco

from domain.world.model import World
from domain.world.pose import Pose
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import Scene
from skills.faults import Change, Disturbance, Spot

SETTLE_S = 1.0  # physics time to let a moved object come to rest [s]
OUTSIDE = (-30.0, -30.0)  # where objects taken out of the factory go [m]


def set_object_pose(scene: Scene, object_id: str, pose: Pose) -> None:
    """Put an object at ``pose`` (centre, world) with zero velocity: an outside hand."""
    body = scene.object_body(object_id)
    jnt = scene.model.body_jntadr[body]
    qadr, vadr = scene.model.jnt_qposadr[jnt], scene.model.jnt_dofadr[jnt]
    scene.data.qpos[qadr : qadr + 3] = pose.position
    scene.data.qpos[qadr + 3 : qadr + 7] = pose.quat
    scene.data.qvel[vadr : vadr + 6] = 0.0
    mujoco.mj_forward(scene.model, scene.data)


def _settle(prims: SimPrimitives) -> None:
    for _ in range(int(SETTLE_S / prims.model.opt.timestep)):
        prims.step()


def resting(world: World, scene: Scene, object_id: str) -> tuple[str, Pose] | None:
    """(surface, local pose) of an object resting on a surface in the physics, or None."""
    pose = scene.object_pose(object_id)
    for s in world.surfaces.values():
        local = world_surface_pose(world, scene, s.id).inverse() @ pose
        x, y, z = local.position
        if s.contains(x, y) and abs(z - world.object(object_id).size[2] / 2) < 0.02:
            return s.id, local
    return None


def world_surface_pose(world: World, scene: Scene, surface_id: str) -> Pose:
    s = world.surface(surface_id)
    if s.carried_by is None:
        return s.origin
    return scene.base_pose(s.carried_by) @ s.origin


def _put_on(
    world: World, scene: Scene, obj_id: str, surface: str, x: float, y: float, yaw: float
) -> None:
    h = world.object(obj_id).size[2]
    local = Pose.from_xyz_yaw(x, y, h / 2 + 0.002, yaw)
    set_object_pose(scene, obj_id, world_surface_pose(world, scene, surface) @ local)


def object_displaced(
    world: World, prims: SimPrimitives, rng: random.Random, b: Mapping[str, Any]
) -> Change | None:
    rest = resting(world, prims.scene, b["object"])
    if rest is None:
        return None
    surface, local = rest
    s = world.surface(surface)
    half = max(world.object(b["object"]).size[:2]) / 2
    for _ in range(100):
        r, a = rng.uniform(0.05, 0.10), rng.uniform(-math.pi, math.pi)
        x, y = local.position[0] + r * math.cos(a), local.position[1] + r * math.sin(a)
        if s.contains(x, y, margin=half + 0.03) and _clear(
            world, prims.scene, b["object"], surface, x, y
        ):
            spot = Spot(
                surface, round(x, 4), round(y, 4), round(local.yaw + rng.uniform(-0.3, 0.3), 4)
            )
            return Change(
                b["object"], spot, f"{b['object']} displaced on {surface} to ({x:.3f}, {y:.3f})"
            )
    return None


def _clear(world: World, scene: Scene, obj_id: str, surface: str, x: float, y: float) -> bool:
    me = math.hypot(*world.object(obj_id).size[:2]) / 2
    for other in world.objects:
        if other == obj_id:
            continue
        rest = resting(world, scene, other)
        if rest is not None and rest[0] == surface:
            ox, oy = rest[1].position[:2]
            if (
                math.hypot(x - ox, y - oy)
                < me + math.hypot(*world.object(other).size[:2]) / 2 + 0.02
            ):
                return False
    return True


def place_occupied(
    world: World, prims: SimPrimitives, rng: random.Random, b: Mapping[str, Any]
) -> Change | None:
    """Another resting object is put where the place is about to go."""
    for other in sorted(world.objects):
        if other != b["object"] and resting(world, prims.scene, other) is not None:
            spot = Spot(b["surface"], float(b["x"]), float(b["y"]))
            return Change(
                other, spot, f"{other} put on {b['surface']} at ({b['x']:.3f}, {b['y']:.3f})"
            )
    return None


def object_removed(
    world: World, prims: SimPrimitives, rng: random.Random, b: Mapping[str, Any]
) -> Change | None:
    return Change(b["object"], None, f"{b['object']} was taken out of the factory")


def grasp_slip(
    world: World, prims: SimPrimitives, rng: random.Random, b: Mapping[str, Any]
) -> Change | None:
    """The grasp gives way: the fingers lose their hold and the object drops."""
    if not prims.gripper_state().holding:
        return None
    return Change(b["object"], None, f"{b['object']} slips from the gripper")


def apply(world: World, prims: SimPrimitives, d: Disturbance) -> None:
    """Make the change in the physics and let it settle: an object put somewhere or taken out
    of the factory, or (grasp_slip) the gripper of ``prims`` opened."""
    if d.kind == "grasp_slip":
        prims.open_gripper()
    elif d.object is None or d.object not in world.objects:
        return
    elif d.removes:
        size = world.object(d.object).size
        set_object_pose(prims.scene, d.object, Pose((*OUTSIDE, size[2] / 2 + 0.01)))
    elif d.put is not None:
        p = d.put
        _put_on(world, prims.scene, d.object, p.surface, p.x, p.y, p.yaw)
    else:
        return
    _settle(prims)


Decide = Callable[[World, SimPrimitives, random.Random, Mapping[str, Any]], Change | None]
BEFORE: dict[str, Decide] = {
    "object_displaced": object_displaced,
    "place_occupied": place_occupied,
    "object_removed": object_removed,
}
AFTER: dict[str, Decide] = {"grasp_slip": grasp_slip}
