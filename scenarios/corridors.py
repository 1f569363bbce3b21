"""Two rooms and a doorway: ``corridor_layout(seed, models)``, the floor where an idle robot can
stand in the only way between two stations.

A wall with one doorway (1.8-2.1 m wide, anywhere along it) splits the floor into two rooms of
4-5 m; each room has one station with its table against the room's outer wall (the station
facing it, anywhere along it). A PR2 is docked at the first room's station with one part on the
table in its reach; a Little Helper stands idle in the doorway, along or across it. The goal,
``part1 on table b``, makes the PR2 carry the part through the doorway: past the Little Helper
only once it has been moved aside. Every layout goes through the load-time checks; one that
fails them is rejected (:class:`scenarios.layouts.Rejected`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping

from domain.world.entities import Obstacle, OnSurface, Robot, RobotModel, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.checks import check_world
from scenarios.errors import ScenarioError
from scenarios.layouts import Layout, Rejected, add_station_table, reachable_spot
from scenarios.loader import add_platform

ROOM = (4.0, 5.0)  # [m] each room's width (along x)
DEPTH = (4.5, 6.0)  # [m] the floor's depth (along y)
WALL = 0.2  # [m] the wall's thickness
DOOR = (1.8, 2.1)  # [m] the doorway's width: a PR2 turning holding a part (1.6 m), not two robots
WALL_HEIGHT = 2.0  # [m]
BEHIND = 0.25  # [m] between a table and the wall it stands against
GOAL = "part1 on table b"


def corridor_layout(seed: int, models: Mapping[str, RobotModel]) -> Layout:
    """The two-room layout of ``seed``; raises :class:`Rejected` when it fails the checks."""
    rng = random.Random(seed)
    room, depth = round(rng.uniform(*ROOM), 3), round(rng.uniform(*DEPTH), 3)
    world = World(f"corridor-{seed}")
    world.floor = (round(2 * room + WALL, 3), depth)
    door_w = rng.uniform(*DOOR)
    door_y = rng.uniform(door_w / 2 + 1.0, depth - door_w / 2 - 1.0)
    _add_wall(world, room, depth, door_y, door_w)
    for name, outer, yaw in (("a", 0.0, math.pi), ("b", world.floor[0], 0.0)):
        width, length = rng.uniform(0.55, 0.75), rng.uniform(0.9, 1.3)
        inward = 1.0 if outer == 0.0 else -1.0
        x = outer + inward * (BEHIND + width + 0.10)  # the station point: table + GAP in front
        y = rng.uniform(length / 2 + 0.6, depth - length / 2 - 0.6)
        add_station_table(world, (x, y), yaw, length, width, rng.uniform(0.7, 0.85), name)
    pr2, lh = models["pr2"], models["little_helper"]
    station = world.station("station_a")
    world.add_robot(
        Robot("pr2", "pr2", "pr2", pr2.capabilities, pr2.base_at(station.pose), station.id)
    )
    across = rng.random() < 0.5
    pose = Pose.from_xyz_yaw(room + WALL / 2, door_y, 0.0, math.pi / 2 if across else 0.0)
    world.add_robot(Robot("helper", "little helper", "little_helper", lh.capabilities, pose, None))
    if lh.platform is not None:
        add_platform(world, "helper", lh, "helper_platform", "helper platform")
    size = (0.06, 0.06, round(rng.uniform(0.08, 0.12), 3))
    spot = reachable_spot(world, rng, world.surface("table_a"), size, ["pr2"], models)
    if spot is None:
        raise Rejected(f"corridor {seed}: no spot on table a in the PR2's reach")
    local = Pose.from_xyz_yaw(spot[0], spot[1], size[2] / 2, math.pi / 2)
    world.add_object(WorldObject("part1", "part 1", "part", size, 0.4, OnSurface("table_a", local)))
    try:
        check_world(world, f"corridor {seed}", models)
    except ScenarioError as e:
        raise Rejected(str(e)) from e
    door = "across" if across else "along"
    return Layout(world, seed, f"two rooms, a {door_w:.2f} m doorway, the helper {door} it")


def _add_wall(world: World, room: float, depth: float, door_y: float, door_w: float) -> None:
    """The wall between the rooms at x = ``room``, in two pieces either side of the doorway."""
    low, high = door_y - door_w / 2, door_y + door_w / 2
    edge = 0.01  # [m] inside the floor's edges (no robot passes 1 cm)
    for k, (y0, y1) in enumerate(((edge, low), (high, depth - edge))):
        pose = Pose.from_xyz_yaw(room + WALL / 2, (y0 + y1) / 2, 0.0, 0.0)
        size = (WALL, round(y1 - y0, 3), WALL_HEIGHT)
        world.add_obstacle(Obstacle(f"wall_{k + 1}", f"wall {k + 1}", size, pose))
