"""Random factories for the physics: ``random_layout(seed, models)``.

A layout has 2-6 stations on a grid of cells (one station and one table per cell, the station
facing any direction, the table 0.6-0.9 m high and of varied size, the station anywhere along the
table's near edge), pillars between the cells, 1-3 robots of both models (docked at a station or
standing on a free spot of the floor) and 2-8 box-shaped objects of varied sizes and masses, each
narrow enough for both grippers and light enough for both arms. Each object lies where some robot
of the layout reaches it from the table's station.

Every layout goes through the load-time checks (:func:`scenarios.checks.check_world`); a layout
that fails them is *rejected* (:class:`Rejected` names why), never silently fixed. ``goals``
draws "object on table" goals, optionally among the pairs a geometric check accepts.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

import numpy as np

from domain.world.entities import (
    Obstacle,
    OnSurface,
    Robot,
    RobotModel,
    Station,
    Surface,
    WorldObject,
)
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.checks import check_world, reach_gap
from scenarios.errors import ScenarioError
from scenarios.loader import add_platform

CELL = 4.0  # side of a cell (one station and its table) [m]
AISLE = 2.4  # the aisle along the floor's bottom edge, where free robots start [m]: wide
# enough for a Little Helper (1.2 x 0.72 m, arm out) to turn in place in it
SLOT = 2.2  # spacing of the start spots in the aisle [m]
COLUMNS = 3
HEIGHTS = (0.6, 0.9)  # table top height range [m]
LENGTHS, WIDTHS = (0.9, 1.6), (0.55, 0.8)  # table size ranges [m]
GAP = 0.10  # from a station point to its table's near edge [m] (room for the PR2's elbow when it docks)
OBJECT_X, OBJECT_Y, OBJECT_Z = (0.06, 0.14), (0.05, 0.07), (0.06, 0.12)  # [m]
MASS = (0.2, 1.2)  # [kg]; under the PR2's payload
SPACING = 0.05  # clearance between objects on a table [m]
MODEL_NAMES = ("little_helper", "pr2")
MARGIN = 0.04  # objects lie this far inside the arm's reach shell (docking and sensing errors) [m]


@dataclass(frozen=True)
class Layout:
    world: World
    seed: int
    summary: str  # e.g. "4 stations, 2 robots (little_helper, pr2), 5 objects, 1 pillar"


class Rejected(ScenarioError):
    """A drawn layout failed a sanity check."""


def random_layout(seed: int, models: Mapping[str, RobotModel]) -> Layout:
    """A random layout for ``seed``; raises :class:`Rejected` when it fails the checks."""
    rng = random.Random(seed)
    n = rng.randint(2, 6)
    world = World(f"layout-{seed}")
    rows = math.ceil(n / COLUMNS)
    world.floor = (min(n, COLUMNS) * CELL, AISLE + rows * CELL)
    for k in range(n):
        _add_cell(world, rng, k)
    pillars = _add_pillars(world, rng)
    robot_models = _robot_models(rng)
    _add_robots(world, rng, robot_models, models)
    _add_objects(world, rng, models)
    source = f"layout {seed}"
    try:
        check_world(world, source, models)
    except ScenarioError as e:
        raise Rejected(str(e)) from e
    if len(world.objects) < 2:
        raise Rejected(f"{source}: fewer than 2 objects within some robot's reach")
    summary = (
        f"{n} stations, {len(world.robots)} robots ({', '.join(robot_models)}), "
        f"{len(world.objects)} objects, {pillars} pillars"
    )
    return Layout(world, seed, summary)


def _add_cell(world: World, rng: random.Random, k: int) -> None:
    cx, cy = (k % COLUMNS + 0.5) * CELL, AISLE + (k // COLUMNS + 0.5) * CELL
    yaw = rng.uniform(-math.pi, math.pi)
    facing = np.array([math.cos(yaw), math.sin(yaw)])
    length, width = rng.uniform(*LENGTHS), rng.uniform(*WIDTHS)
    height = rng.uniform(*HEIGHTS)
    along = rng.uniform(0.35, 0.65)  # where the station stands along the near edge
    # the station sits behind the cell centre, so that the table and the docked robot share it
    station = np.array([cx, cy]) - facing * (width / 2 - 0.3)
    xy = (float(station[0]), float(station[1]))
    add_station_table(world, xy, yaw, length, width, height, str(k + 1), along)


def add_station_table(
    world: World,
    station_xy: tuple[float, float],
    yaw: float,
    length: float,
    width: float,
    height: float,
    name: str,
    along: float = 0.5,
) -> None:
    """Station ``station_{name}`` at ``station_xy`` facing ``yaw`` [rad] and its table
    ``table_{name}`` (``length`` along the near edge, ``width`` deep, ``height`` high [m]),
    ``GAP`` in front of it, the station ``along`` (a fraction) of the near edge from its end."""
    facing = np.array([math.cos(yaw), math.sin(yaw)])
    right = np.array([math.sin(yaw), -math.cos(yaw)])
    station = np.array(station_xy)
    corner = station + facing * GAP - right * along * length
    sid = f"station_{name}"
    pose = Pose.from_xyz_yaw(float(station[0]), float(station[1]), 0.0, yaw)
    world.add_station(Station(sid, f"station {name}", pose))
    origin = Pose.from_xyz_yaw(float(corner[0]), float(corner[1]), height, yaw - math.pi / 2)
    size = (round(length, 3), round(width, 3))
    world.add_surface(Surface(f"table_{name}", f"table {name}", "table", size, height, origin, sid))


def _add_pillars(world: World, rng: random.Random) -> int:
    """Pillars at cell corners, where they stand between the cells' work areas."""
    count = 0
    nx, ny = round(world.floor[0] / CELL), round((world.floor[1] - AISLE) / CELL)
    for i in range(1, nx):
        for j in range(1, ny + 1):
            if rng.random() < 0.35:
                side = rng.uniform(0.25, 0.5)
                y = min(AISLE + j * CELL, world.floor[1] - 0.6)
                pose = Pose.from_xyz_yaw(i * CELL, y, 0.0, rng.uniform(0, math.pi))
                count += 1
                world.add_obstacle(
                    Obstacle(f"pillar_{count}", f"pillar {count}", (side, side, 2.5), pose)
                )
    return count


def _robot_models(rng: random.Random) -> list[str]:
    n = rng.randint(1, 3)
    names = list(MODEL_NAMES) if n >= 2 else [rng.choice(MODEL_NAMES)]
    names += [rng.choice(MODEL_NAMES) for _ in range(n - len(names))]
    rng.shuffle(names)
    return names


def _add_robots(
    world: World, rng: random.Random, names: list[str], models: Mapping[str, RobotModel]
) -> None:
    stations = list(world.stations)
    rng.shuffle(stations)
    for i, name in enumerate(names):
        model = models[name]
        rid = f"{name}_{i + 1}"
        if stations and rng.random() < 0.5:
            st: str | None = stations.pop()
            pose = model.base_at(world.station(st).pose)  # type: ignore[arg-type]
        else:
            st, pose = None, _free_spot(world, rng, len(world.robots))
        world.add_robot(Robot(rid, rid.replace("_", " "), name, model.capabilities, pose, st))
        if model.platform is not None:
            add_platform(world, rid, model, f"{rid}_platform", f"{rid} platform")


def _free_spot(world: World, rng: random.Random, i: int) -> Pose:
    """A start in the middle of the aisle along the floor's bottom edge, the ``i``-th robot in
    its own slot, at least ``AISLE / 2`` from the floor's ends."""
    slots = max(1, int((world.floor[0] - AISLE) // SLOT) + 1)
    x = AISLE / 2 + (i % slots) * SLOT + rng.uniform(0.0, 0.2)
    return Pose.from_xyz_yaw(x, AISLE / 2, 0.0, rng.choice((0.0, math.pi)))


def _add_objects(world: World, rng: random.Random, models: Mapping[str, RobotModel]) -> None:
    tables = [s for s in world.surfaces.values() if s.carried_by is None]
    present = sorted({r.model for r in world.robots.values()})
    count = 0
    for _ in range(rng.randint(2, 8)):
        table = rng.choice(tables)
        sx, sy, sz = (round(rng.uniform(*r), 3) for r in (OBJECT_X, OBJECT_Y, OBJECT_Z))
        size = (sx, sy, sz)
        spot = reachable_spot(world, rng, table, size, present, models)
        if spot is None:
            continue
        count += 1
        oid = f"part{count}"
        local = Pose.from_xyz_yaw(spot[0], spot[1], size[2] / 2, math.pi / 2)
        mass = round(rng.uniform(*MASS), 2)
        world.add_object(
            WorldObject(oid, f"part {count}", "part", size, mass, OnSurface(table.id, local))
        )


def reachable_spot(
    world: World,
    rng: random.Random,
    table: Surface,
    size: tuple[float, float, float],
    present: list[str],
    models: Mapping[str, RobotModel],
    deep: float = 0.45,
    every: bool = False,
) -> tuple[float, float] | None:
    """A free spot near the station (objects turned 90 deg: ``size[1]`` along the table), at
    most ``deep`` [m] from the near edge, that some robot model of the layout reaches (with
    ``every``: each of them); None after a few tries."""
    assert table.station is not None
    station = world.station(table.station).pose
    along = (station.inverse() @ table.origin).inverse().t  # the station point in table frame
    for _ in range(20):
        x = along[0] + rng.uniform(-0.3, 0.3)
        y = rng.uniform(size[0] / 2 + 0.06, min(deep, table.size[1] - size[0] / 2 - 0.04))
        if not (size[1] / 2 + 0.04 <= x <= table.size[0] - size[1] / 2 - 0.04):
            continue
        if _crowded(world, table.id, x, y, size):
            continue
        point = table.origin @ Pose((x, y, size[2] / 2))  # the object's centre
        inside = [_in_shell(models[name], station, point) for name in present]
        if all(inside) if every else any(inside):
            return round(x, 3), round(y, 3)
    return None


def _in_shell(model: RobotModel, station: Pose, point: Pose) -> bool:
    """Whether ``point`` lies ``MARGIN`` inside the reach shell of ``model`` docked at
    ``station`` (False for a model without reach data)."""
    reach = model.reach
    if reach is None:
        return False
    shell = replace(reach, reach_min=reach.reach_min + MARGIN, reach_max=reach.reach_max - MARGIN)
    return reach_gap(shell, model.base_at(station), point.t[None, :])[0] == 0.0


def _crowded(world: World, surface: str, x: float, y: float, size: tuple[float, ...]) -> bool:
    me = math.hypot(size[0], size[1]) / 2
    for o in world.objects_on(surface):
        ox, oy = world.local_xy(o.id)
        if math.hypot(x - ox, y - oy) < me + math.hypot(o.size[0], o.size[1]) / 2 + SPACING:
            return True
    return False


def goals(
    layout: Layout,
    rng: random.Random,
    count: int = 1,
    feasible: Callable[[str, str], bool] | None = None,
) -> list[str]:
    """Up to ``count`` goal texts "partK on table J", each object to another station's table,
    among the (object, table) pairs that ``feasible`` accepts (default: all)."""
    world = layout.world
    objects = sorted(world.objects)
    rng.shuffle(objects)
    tables = sorted(s.id for s in world.surfaces.values() if s.carried_by is None)
    out: list[str] = []
    for oid in objects:
        here = world.object(oid).location.surface  # type: ignore[union-attr]
        options = [t for t in tables if t != here and (feasible is None or feasible(oid, t))]
        if options and len(out) < count:
            out.append(f"{oid} on {world.surface(rng.choice(options)).label}")
    return out


def _deg(yaw: float) -> float:
    return round(math.degrees(yaw), 6)


def _xy(pose: Pose) -> str:
    return f"[{pose.position[0]:.6f}, {pose.position[1]:.6f}, {_deg(pose.yaw)}]"


def to_toml(layout: Layout) -> str:
    """The layout as a scenario file (``skillplan run FILE.toml`` reproduces a bench job)."""
    w = layout.world
    out = [
        f"# random layout, seed {layout.seed}: {layout.summary}",
        "[scenario]",
        f'name = "{w.name}"',
        f'description = "random layout {layout.seed}: {layout.summary}"',
        f"floor = [{w.floor[0]}, {w.floor[1]}]",
    ]
    for s in w.stations.values():
        out += [
            "",
            "[[stations]]",
            f'id = "{s.id}"',
            f'label = "{s.label}"',
            f"pose = {_xy(s.pose)}",
        ]
    for t in w.surfaces.values():
        if t.carried_by is None:
            out += ["", "[[surfaces]]", f'id = "{t.id}"', f'label = "{t.label}"', 'kind = "table"']
            out += [f"size = [{t.size[0]}, {t.size[1]}]", f"height = {t.height:.6f}"]
            out += [f"origin = {_xy(t.origin)}", f'station = "{t.station}"']
    for o in w.obstacles.values():
        out += [
            "",
            "[[obstacles]]",
            f'id = "{o.id}"',
            f"size = {list(o.size)}",
            f"pose = {_xy(o.pose)}",
        ]
    for r in w.robots.values():
        out += ["", "[[robots]]", f'id = "{r.id}"', f'label = "{r.label}"', f'model = "{r.model}"']
        out.append(f'station = "{r.station}"' if r.station else f"start = {_xy(r.pose)}")
        p = w.platform_of(r.id)
        if p is not None:
            out.append(f'platform = {{ id = "{p.id}", label = "{p.label}" }}')
    for obj in w.objects.values():
        loc = obj.location
        assert isinstance(loc, OnSurface)
        out += ["", "[[objects]]", f'id = "{obj.id}"', f'label = "{obj.label}"', 'kind = "part"']
        out += [f"size = {list(obj.size)}", f"mass = {obj.mass}", f'on = "{loc.surface}"']
        out.append(f"at = {_xy(loc.local)}")
    return "\n".join(out) + "\n"
