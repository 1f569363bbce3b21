"""The placement sampler: a free, reachable spot on a surface for an object.

Candidates are a grid over the surface (vectorised); a spot must hold the whole footprint (object
aligned with the surface frame), be within the arm's reach from where the robot will stand, and
keep ``GAP`` from the bounding boxes of the objects already there (so that neither blocks the
other's grasp). Among the valid spots it prefers
those straight ahead of the robot (in its cameras' view, so the place can be verified) and near the
median reach distance (away from the reach limits), with seeded jitter; spots ``REACH_MARGIN``
inside the reach shell are taken before the shell's rim, so that the robot can pick the object
again from its dock, and spots beside other objects before those in front of them (between the
robot and an object, where the placed one would hide it from the cameras) and those the arm reaches
without passing over another object (one near the line from the shoulder to the spot: the arm comes
in at about the height of what stands on the table, and its elbow or forearm meets it). Spots near
one where this robot's place already failed to reach (``World.bad_spots``) are left out.
"""

from __future__ import annotations

import numpy as np

from domain.world.entities import OnSurface, WorldObject
from domain.world.pose import Pose
from skills.context import SkillContext
from skills.geometry import footprint, placed_size

STEP = 0.025  # grid step [m]
GAP = 0.065  # clearance to other objects [m]: room for the open fingers of a later top grasp of
# either object (up to 3 cm beside a 5 cm wide box for an 11 cm gripper, 1 cm pads, the 1.5 cm arm
# collision clearance, and detection noise)
EDGE = 0.04  # clearance to the surface's edges [m]
BAD_RADIUS = 0.08  # keep this far from spots where a place failed to reach [m]
ARM_CLEAR = 0.06  # [m] half the width the arm sweeps along its reach (links and their clearance):
# 4 robots seed 19, an elbow met a part 6.7 cm beside its reach's line, 3/4 of the way out
REACH_MARGIN = 0.02  # spots this far inside the reach shell are preferred [m]: the object must stay
# pickable where it lands, and the pick's check takes the base 1 cm behind its dock (docking slack)
# and sees the object within detection noise (~3 mm) of the spot


def _robot_base(ctx: SkillContext, surface_id: str) -> Pose:
    """Where the robot stands when it places on the surface."""
    surface, robot = ctx.world.surface(surface_id), ctx.world.robot(ctx.robot)
    if surface.station is None or robot.station == surface.station:
        return robot.pose
    return ctx.profile.model.base_at(ctx.world.station(surface.station).pose)


def _occupied(ctx: SkillContext, surface_id: str, obj: WorldObject, xy: np.ndarray) -> np.ndarray:
    """(N,) mask of grid spots whose footprint box touches another object's bounding box."""
    half = np.array(placed_size(ctx.world, surface_id, obj)) / 2 + GAP
    hit = np.zeros(len(xy), dtype=bool)
    for other in ctx.world.objects_on(surface_id):
        if other.id == obj.id or not isinstance(other.location, OnSurface):
            continue
        quad = footprint(other, other.location.local)  # (4, 2)
        lo, hi = quad.min(axis=0) - half, quad.max(axis=0) + half
        hit |= np.all((xy > lo) & (xy < hi), axis=1)
    return hit


def _in_front(
    ctx: SkillContext, surface_id: str, obj: WorldObject, xy: np.ndarray, eye: np.ndarray
) -> np.ndarray:
    """(N,) mask of spots (world ``xy``) between ``eye`` (the robot's base, under its cameras)
    and another object on the surface, near its line of sight: an object placed there hides
    that one from the robot's cameras."""
    hit = np.zeros(len(xy), dtype=bool)
    mine = float(np.hypot(*obj.size[:2])) / 2
    for other in ctx.world.objects_on(surface_id):
        if other.id == obj.id or not isinstance(other.location, OnSurface):
            continue
        d = ctx.world.object_pose(other.id).t[:2] - eye
        rel = xy - eye
        t = rel @ d / max(float(d @ d), 1e-9)  # (N,) along the line of sight, 1 at the object
        side = np.linalg.norm(rel - t[:, None] * d[None, :], axis=1)
        near = side < mine + float(np.hypot(*other.size[:2])) / 2
        hit |= near & (t > 0.0) & (t < 1.0)
    return hit


def _reaches_over(
    ctx: SkillContext, surface_id: str, obj: WorldObject, xy: np.ndarray, shoulder: np.ndarray
) -> np.ndarray:
    """(N,) mask of spots (world ``xy``) whose reach from ``shoulder`` (planar) passes over
    another object on the surface: the object between the shoulder and the spot, within its
    half diagonal and ``ARM_CLEAR`` of the line."""
    hit = np.zeros(len(xy), dtype=bool)
    rel = xy - shoulder  # (N, 2)
    reach = np.maximum(np.einsum("ij,ij->i", rel, rel), 1e-9)
    for other in ctx.world.objects_on(surface_id):
        if other.id == obj.id or not isinstance(other.location, OnSurface):
            continue
        o = ctx.world.object_pose(other.id).t[:2] - shoulder
        t = rel @ o / reach  # (N,) the object's place along each reach, 1 at the spot
        side = np.abs(rel[:, 0] * o[1] - rel[:, 1] * o[0]) / np.sqrt(reach)
        hit |= (t > 0.0) & (t < 1.0) & (side < float(np.hypot(*other.size[:2])) / 2 + ARM_CLEAR)
    return hit


def _failed_before(ctx: SkillContext, surface_id: str, xy: np.ndarray) -> np.ndarray:
    """(N,) mask of grid spots near a spot where this robot's place already failed to reach."""
    bad = [(x, y) for r, s, x, y in ctx.world.bad_spots if r == ctx.robot and s == surface_id]
    if not bad:
        return np.zeros(len(xy), dtype=bool)
    d = np.linalg.norm(xy[:, None, :] - np.array(bad)[None, :, :], axis=2)  # (N, k)
    return np.any(d < BAD_RADIUS, axis=1)


def sample_spot(ctx: SkillContext, surface_id: str, obj: WorldObject) -> tuple[float, float] | None:
    """A free spot (x, y) [m] on the surface within reach; None if there is none."""
    surface = ctx.world.surface(surface_id)
    half = np.array(placed_size(ctx.world, surface_id, obj)) / 2 + EDGE
    xs = np.arange(half[0], surface.size[0] - half[0] + 1e-9, STEP)
    ys = np.arange(half[1], surface.size[1] - half[1] + 1e-9, STEP)
    if not len(xs) or not len(ys):
        return None
    xy = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)  # (N, 2)
    pose = ctx.world.surface_pose(surface_id)
    local = np.column_stack([xy, np.full(len(xy), obj.size[2] / 2)])
    world = local @ pose.rotation.T + pose.t  # (N, 3)
    shoulder = np.array(ctx.profile.shoulder(_robot_base(ctx, surface_id)))
    dist = np.linalg.norm(world - shoulder, axis=1)
    ok = (dist >= ctx.profile.reach_min) & (dist <= ctx.profile.reach_max)
    ok &= ~_occupied(ctx, surface_id, obj, xy)
    ok &= ~_failed_before(ctx, surface_id, xy)
    if not ok.any():
        return None
    inner = ok & (dist >= ctx.profile.reach_min + REACH_MARGIN)
    inner &= dist <= ctx.profile.reach_max - REACH_MARGIN
    if inner.any():  # else the shell's rim: placed, though a later pick may not reach it
        ok = inner
    base = _robot_base(ctx, surface_id)
    free = ok & ~_reaches_over(ctx, surface_id, obj, world[:, :2], shoulder[:2])
    if free.any():  # else reached over another object, as the arm's planning allows
        ok = free
    clear = ok & ~_in_front(ctx, surface_id, obj, world[:, :2], base.t[:2])
    if clear.any():  # else in front of another object: placed, though it hides that one
        ok = clear
    rel = (world[:, :2] - base.t[:2]) @ base.rotation[:2, :2]  # (N, 2) in the base frame
    planar = np.linalg.norm(world[:, :2] - shoulder[:2], axis=1)
    target = float(np.median(planar[ok]))
    # straight ahead of the robot (where its cameras look), at a comfortable reach
    jitter = np.random.default_rng(ctx.rng.getrandbits(32)).uniform(0.0, STEP, len(xy))
    score = np.abs(rel[:, 1]) + 0.5 * np.abs(planar - target) + jitter
    best = int(np.argmin(np.where(ok, score, np.inf)))
    return round(float(xy[best, 0]), 3), round(float(xy[best, 1]), 3)
