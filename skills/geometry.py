"""Geometry the skills share: place poses, footprints, overlap and reach tests."""

from __future__ import annotations

import math

import numpy as np

from domain.entities import OnSurface, WorldObject
from domain.pose import Pose
from domain.world import World


def place_target(world: World, surface_id: str, obj: WorldObject, x: float, y: float) -> Pose:
    """World pose of the object's centre resting on the surface over (x, y) [m], aligned with
    the surface frame (yaw 0 in it)."""
    return world.surface_pose(surface_id) @ Pose((x, y, obj.size[2] / 2))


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
    mine = _corners(x, y, 0.0, obj.size[0], obj.size[1])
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
    return all(s.contains(float(px), float(py)) for px, py in _corners(x, y, 0.0, *obj.size[:2]))
