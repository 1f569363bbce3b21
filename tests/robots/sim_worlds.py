"""Small worlds for the simulation tests: one robot at a station, a table in front of it.

The station is at (1.0, 1.0) facing +x; the table's corner frame is turned by -90 deg so that it
spans x = 1.1 .. 1.7 (0.6 m deep) and y = 0.6 .. 1.4 in the world, its top at ``height``.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.world.entities import Obstacle, OnSurface, Robot, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import get_profile

STATION = Pose.from_xyz_yaw(1.0, 1.0, 0.0, 0.0)
TABLE_ORIGIN = Pose.from_xyz_yaw(1.1, 1.4, 0.75, -math.pi / 2)
TABLE_SIZE = (0.8, 0.6)


def table_world(
    robot_model: str,
    boxes: dict[str, tuple[float, float, tuple[float, float, float], float]] | None = None,
    *,
    height: float = 0.75,
    obstacles: dict[str, tuple[tuple[float, float, float], tuple[float, float]]] | None = None,
) -> World:
    """A world with robot ``r1`` of ``robot_model`` docked at the station and the table.

    boxes: object id -> (x, y) in the table frame [m], size (x, y, z) [m], mass [kg].
    obstacles: obstacle id -> size (x, y, z) [m], bottom centre (x, y) on the floor [m].
    """
    world = World("test_table")
    world.floor = (4.0, 3.0)
    world.add_station(Station("st", "station", STATION))
    origin = Pose((TABLE_ORIGIN.position[0], TABLE_ORIGIN.position[1], height), TABLE_ORIGIN.quat)
    world.add_surface(Surface("table", "table", "table", TABLE_SIZE, height, origin, station="st"))
    profile = get_profile(robot_model)
    model = profile.skill.model
    pose = model.base_at(STATION)
    world.add_robot(Robot("r1", "robot", robot_model, model.capabilities, pose, station="st"))
    for oid, (size, (x, y)) in (obstacles or {}).items():
        world.add_obstacle(Obstacle(oid, oid, size, Pose.from_xyz_yaw(x, y)))
    for oid, (x, y, size, mass) in (boxes or {}).items():
        local = Pose((x, y, size[2] / 2))
        world.add_object(WorldObject(oid, oid, "box", size, mass, OnSurface("table", local)))
    return world


def table_xy(world_x: float, world_y: float) -> tuple[float, float]:
    """Table-frame (x, y) of a world point (x, y) on the table."""
    return TABLE_ORIGIN.position[1] - world_y, world_x - TABLE_ORIGIN.position[0]


DOWN = ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0))  # tool z down, closing along y


def down_pose(x: float, y: float, z: float) -> Pose:
    """A top-down tool pose at (x, y, z) [m]: approach axis -z, fingers closing along y."""
    return Pose.from_rotation(np.array(DOWN), (x, y, z))


def lowest_point(model: mujoco.MjModel, data: mujoco.MjData, geoms: NDArray | list[int]) -> float:
    """Lowest z [m] over box geoms (their rotated half sizes)."""
    out = np.inf
    for g in geoms:
        r = data.geom_xmat[g].reshape(3, 3)
        out = min(out, float(data.geom_xpos[g][2] - np.abs(r[2]) @ model.geom_size[g]))
    return out
