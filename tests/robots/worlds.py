"""Worlds for the robots tests, built programmatically (no scenario file needed)."""

from __future__ import annotations

import math

from domain.world.entities import InGripper, OnSurface, Robot, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import get_profile

TABLE_HEIGHT = 0.75


def add_robot(
    world: World, robot_id: str, model: str, pose: Pose, station: str | None = None
) -> None:
    """Add a robot of ``model`` at base ``pose``, with its platform when it carries one."""
    m = get_profile(model).skill.model
    world.add_robot(Robot(robot_id, robot_id, model, m.capabilities, pose, station))
    if m.platform is not None:
        p = m.platform
        world.add_surface(
            Surface(
                f"{robot_id}_platform",
                "platform",
                "platform",
                p.size,
                0.0,
                p.origin,
                carried_by=robot_id,
            )
        )


def add_table(
    world: World, table_id: str, station: Pose, size: tuple[float, float] = (1.2, 0.8)
) -> None:
    """A station at ``station`` and a table in front of it, 5 cm beyond the station point, centred
    on the station's line of sight; seen from the robot, the table frame's x axis runs left to right
    along the near edge and its y axis points away."""
    sid = f"{table_id}_station"
    world.add_station(Station(sid, sid, station))
    length, _ = size
    corner = station @ Pose.from_xyz_yaw(0.05, length / 2, TABLE_HEIGHT, -math.pi / 2)
    world.add_surface(Surface(table_id, table_id, "table", size, TABLE_HEIGHT, corner, station=sid))


def box(
    object_id: str,
    mass: float,
    on: str,
    x: float,
    y: float,
    size: tuple[float, float, float] = (0.16, 0.07, 0.10),
) -> WorldObject:
    """A box resting on surface ``on`` with its centre over (x, y) [m] of the surface frame."""
    local = Pose.from_xyz_yaw(x, y, size[2] / 2, 0.0)
    return WorldObject(object_id, object_id, "box", size, mass, OnSurface(on, local))


def two_robot_world() -> World:
    """A 10 x 8 m hall: the PR2 docked at table A, table B 5 m further along x; the Little Helper
    with a box on its platform, 5 m from its station at table C (facing +y)."""
    w = World("two_robots")
    w.floor = (10.0, 8.0)
    add_table(w, "table_a", Pose.from_xyz_yaw(2.0, 2.0, 0.0, 0.0))
    add_table(w, "table_b", Pose.from_xyz_yaw(7.0, 2.0, 0.0, 0.0))
    add_table(w, "table_c", Pose.from_xyz_yaw(6.5, 5.6, 0.0, math.pi / 2))
    pr2 = get_profile("pr2").skill.model
    add_robot(w, "pr2", "pr2", pr2.base_at(w.station("table_a_station").pose), "table_a_station")
    add_robot(w, "lh", "little_helper", Pose.from_xyz_yaw(1.5, 5.0, 0.0, 0.0))
    w.add_object(box("light_box", 0.2, "table_a", 0.4, 0.3))
    w.add_object(box("heavy_box", 2.0, "table_a", 0.8, 0.3))
    w.add_object(box("far_box", 1.0, "table_b", 0.6, 0.3))
    w.add_object(box("carried_box", 1.0, "lh_platform", 0.30, 0.55))
    return w


def holding_world(model: str, mass: float) -> World:
    """One robot of ``model`` holding a box of ``mass`` [kg] (grasped top-down, centred)."""
    w = World("holding")
    add_robot(w, "r", model, Pose.from_xyz_yaw(3.0, 3.0, 0.0, 0.0))
    w.add_object(WorldObject("b", "b", "box", (0.16, 0.07, 0.10), mass, InGripper("r", Pose())))
    return w
