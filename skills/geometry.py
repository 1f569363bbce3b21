"""Geometry the skills share: place poses, footprints, overlap and reach tests."""

from __future__ import annotations

import math

import numpy as np

from domain.world.entities import InGripper, OnSurface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose


def place_yaw(world: World, surface_id: str, obj: WorldObject) -> float:
    """The object's yaw [rad] in the surface frame when it is placed: 0 (aligned with the
    surface frame), unless the robot holds it in a side grasp; then the quarter turn that
    points the tool's approach most nearly along the robot's forward direction (an arm reaches
    ahead, not sideways)."""
    loc = obj.location
    if not isinstance(loc, InGripper):
        return 0.0
    approach = loc.grasp.inverse().rotation[:, 2]  # the tool's z axis in the object frame
    if abs(approach[2]) > 0.7:
        return 0.0  # from above: any yaw suits the wrist
    forward = world.robot(loc.robot).pose.rotation[:2, 0]
    surface = world.surface_pose(surface_id).rotation
    best, yaw = -2.0, 0.0
    for k in range(4):
        turn = Pose.from_xyz_yaw(0.0, 0.0, 0.0, k * math.pi / 2).rotation
        score = float(((surface @ turn @ approach)[:2]) @ forward)
        if score > best + 1e-9:
            best, yaw = score, k * math.pi / 2
    return yaw


def place_target(world: World, surface_id: str, obj: WorldObject, x: float, y: float) -> Pose:
    """World pose of the object's centre resting on the surface over (x, y) [m], turned by
    :func:`place_yaw` in the surface frame."""
    yaw = place_yaw(world, surface_id, obj)
    return world.surface_pose(surface_id) @ Pose.from_xyz_yaw(x, y, obj.size[2] / 2, yaw)


def placed_size(world: World, surface_id: str, obj: WorldObject) -> tuple[float, float]:
    """The footprint (along x, along y) [m] of the object placed on the surface."""
    turned = abs(math.sin(place_yaw(world, surface_id, obj))) > 0.5
    return (obj.size[1], obj.size[0]) if turned else (obj.size[0], obj.size[1])


def _corners(cx: float, cy: float, yaw: float, sx: float, sy: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    pts = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) / 2
    rot = np.array([[c, -s], [s, c]])
    return pts @ rot.T + np.array([cx, cy])  # (4, 2)


def rectangles_overlap(a: np.ndarray, b: np.ndarray, gap: float = 0.0) -> bool:
    """Separating-axis test of two convex quads (4, 2) [m], grown by ``gap`` [m]."""
    for quad in (a, b):
        for i in range(4):
            edge = quad[(i + 1) % 4] - quad[i]
            axis = np.array([-edge[1], edge[0]]) / (np.linalg.norm(edge) + 1e-12)
            pa, pb = a @ axis, b @ axis
            if pa.max() + gap <= pb.min() or pb.max() + gap <= pa.min():
                return False
    return True


def footprint(obj: WorldObject, local: Pose) -> np.ndarray:
    """The object's footprint (4, 2) in the surface frame for centre frame ``local``."""
    return _corners(local.position[0], local.position[1], local.yaw, obj.size[0], obj.size[1])


def occupants(
    world: World, surface_id: str, obj: WorldObject, x: float, y: float, gap: float = 0.01
) -> list[str]:
    """Ids of objects on the surface whose footprint overlaps ``obj`` placed at (x, y)."""
    mine = _corners(x, y, 0.0, *placed_size(world, surface_id, obj))
    hits = []
    for other in world.objects_on(surface_id):
        if other.id == obj.id:
            continue
        assert isinstance(other.location, OnSurface)  # objects_on returns only these
        local = other.location.local
        if rectangles_overlap(mine, footprint(other, local), gap):
            hits.append(other.id)
    return hits


def fits_on(world: World, surface_id: str, obj: WorldObject, x: float, y: float) -> bool:
    """Whether the whole footprint at (x, y) lies on the surface top."""
    s = world.surface(surface_id)
    corners = _corners(x, y, 0.0, *placed_size(world, surface_id, obj))
    return all(s.contains(float(px), float(py)) for px, py in corners)
