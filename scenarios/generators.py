"""Generated robot-logistics problems: stations with a table each, objects on the tables, robots
starting away from every station, and goals that move objects between tables.

Every generated problem is solvable by construction: each goal object's target table is another
station's table with room for it, and the robots can reach every station.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from domain.world.entities import OnSurface, Robot, RobotModel, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.loader import add_platform

TABLE = (1.6, 0.8)  # table size [m]
TABLE_HEIGHT = 0.75  # [m]
SPACING = 4.0  # distance between stations on the grid [m]
BOX = (0.16, 0.07, 0.10)  # object size [m]
SLOTS_X, SLOTS_Y = (0.20, 0.45, 0.70, 0.95, 1.20, 1.45), (0.20, 0.55)


@dataclass(frozen=True)
class Generated:
    world: World
    goal: str  # the operator's goal text
    params: dict[str, object]


def logistics(
    stations: int,
    objects: int,
    goals: int,
    models: Mapping[str, RobotModel],
    robots: Sequence[str] = ("little_helper",),
    seed: int = 0,
) -> Generated:
    """A problem with ``stations`` stations (a table each), ``objects`` boxes and ``goals``
    "box on table" goals, acted on by robots of the given models."""
    if objects > stations * len(SLOTS_X) * len(SLOTS_Y) // 2:
        raise ValueError(f"{objects} objects do not fit on {stations} tables; add stations")
    if goals > objects or stations < 2:
        raise ValueError("need goals <= objects and at least 2 stations")
    rng = random.Random(seed)
    world = World(f"logistics-s{stations}-o{objects}-g{goals}-seed{seed}")
    side = math.ceil(math.sqrt(stations))
    world.floor = (side * SPACING + 2.0, side * SPACING + 2.0)
    for k in range(stations):
        _add_station(world, k, side)
    for i, model_name in enumerate(robots):
        model = models[model_name]
        rid = f"{model_name}_{i + 1}" if len(robots) > 1 else model_name
        pose = Pose.from_xyz_yaw(0.8, 0.8 + 1.5 * i, 0.0)
        world.add_robot(Robot(rid, rid.replace("_", " "), model.name, model.capabilities, pose))
        if model.platform is not None:
            add_platform(world, rid, model, f"{rid}_platform", f"{rid} platform")
    free = [(f"table_{k}", x, y) for k in range(stations) for x in SLOTS_X for y in SLOTS_Y]
    rng.shuffle(free)
    table_of: dict[int, str] = {}
    for n in range(objects):
        table, x, y = free.pop()
        table_of[n] = table
        local = Pose.from_xyz_yaw(x, y, BOX[2] / 2)
        world.add_object(
            WorldObject(f"box_{n}", f"box {n}", "box", BOX, 1.0, OnSurface(table, local))
        )
    clauses = []
    for n in rng.sample(range(objects), goals):
        here = table_of[n]
        target = rng.choice([t for t in (f"table_{k}" for k in range(stations)) if t != here])
        clauses.append(f"box_{n} on {target}")
    params = {
        "stations": stations,
        "objects": objects,
        "goals": goals,
        "robots": list(robots),
        "seed": seed,
    }
    return Generated(world, " and ".join(clauses), params)


def _add_station(world: World, k: int, side: int) -> None:
    gx, gy = k % side, k // side
    x, y = 1.5 + gx * SPACING, 1.0 + gy * SPACING
    world.add_station(
        Station(f"station_{k}", f"station {k}", Pose.from_xyz_yaw(x, y, 0.0, math.pi / 2))
    )
    # the table's near long edge faces the station, 5 cm in front of it
    origin = Pose.from_xyz_yaw(x - TABLE[0] / 2, y + 0.05, TABLE_HEIGHT, 0.0)
    world.add_surface(
        Surface(f"table_{k}", f"table {k}", "table", TABLE, TABLE_HEIGHT, origin, f"station_{k}")
    )
