"""Warehouse floors for the physics at fleet size: ``warehouse(robots, seed, models)``.

Two rows of cells along a central aisle, one station and its table per cell (``robots + 2``
stations). A station faces its row's wall (the table between it and the wall, turned by up to
``TURN`` either way, anywhere along the table's near edge), the table of varied size. The
robots, Little Helpers and PR2s alternating, start in the aisle, at its sides where two cells meet, facing along it, so that none stands in a
station's way in or in the aisle's middle. Each table (0.62-0.75 m high: both arms work there)
holds one or two box-shaped parts, each where every robot model of the floor reaches it from the
table's station (:func:`scenarios.layouts.reachable_spot`), light and narrow enough for both
arms: any robot may do any transport.

Unlike :func:`scenarios.generators.logistics` (the symbolic fleet bench's floors: a grid of
stations every 4 m, robots in a column at one edge, boxes anywhere on the tables, some out of
every arm's reach), every floor here is meant to be driven and handled in MuJoCo: it goes through
the load-time checks (:func:`scenarios.checks.check_world`) and is *rejected*
(:class:`scenarios.layouts.Rejected`) when it fails them, never silently fixed.
:func:`floor_goals` draws "part on table" goals among the pairs a geometric check accepts (the
caller's: reach, IK and a way to drive there are the executor's to judge).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping

from domain.world.entities import OnSurface, Robot, RobotModel, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.checks import check_world
from scenarios.errors import ScenarioError
from scenarios.layouts import (
    CELL,
    LENGTHS,
    MASS,
    OBJECT_X,
    OBJECT_Y,
    OBJECT_Z,
    WIDTHS,
    Layout,
    Rejected,
    add_station_table,
    reachable_spot,
)
from scenarios.loader import add_platform

AISLE = 4.0  # [m] the aisle between the two rows of cells
SIDE = 0.65  # [m] from the aisle's edge to the middle of a robot waiting at its side
TURN = math.radians(20)  # [rad] a station turns this far at most from facing its wall
HEIGHTS = (0.62, 0.75)  # [m] table tops both arms work on (the PR2 found no IK over 0.78 m)
DEEP = 0.32  # [m] parts lie at most this far from a table's near edge (the PR2's reach)
MODEL_CYCLE = ("little_helper", "pr2")
EXTRA_STATIONS = 2  # stations beyond one per robot (free tables to carry to)


def warehouse(robots: int, seed: int, models: Mapping[str, RobotModel]) -> Layout:
    """A floor of ``robots`` robots (>= 1) and ``robots + 2`` stations for ``seed``; raises
    :class:`Rejected` when it fails the load-time checks."""
    if robots < 1:
        raise ScenarioError(f"a warehouse floor needs at least 1 robot, not {robots}")
    missing = [m for m in MODEL_CYCLE if m not in models]
    if missing:
        raise ScenarioError(f"the robot models {missing} are not given; known: {sorted(models)}")
    rng = random.Random(seed)
    stations = robots + EXTRA_STATIONS
    columns = math.ceil(stations / 2)
    world = World(f"warehouse-r{robots}-seed{seed}")
    world.floor = (columns * CELL, 2 * CELL + AISLE)
    for k in range(stations):
        _add_cell(world, rng, k, columns)
    names = [MODEL_CYCLE[i % 2] for i in range(robots)]
    _add_robots(world, rng, names, models)
    _add_parts(world, rng, models)
    source = f"warehouse floor {robots} robots, seed {seed}"
    try:
        check_world(world, source, models)
    except ScenarioError as e:
        raise Rejected(str(e)) from e
    summary = (
        f"{stations} stations, {robots} robots ({', '.join(names)}), {len(world.objects)} parts"
    )
    return Layout(world, seed, summary)


def _add_cell(world: World, rng: random.Random, k: int, columns: int) -> None:
    """Cell ``k``: the bottom row first (its station facing -y), then the top row (+y)."""
    row, col = divmod(k, columns)
    cx = (col + 0.5) * CELL
    cy = CELL / 2 if row == 0 else CELL + AISLE + CELL / 2
    wall = -math.pi / 2 if row == 0 else math.pi / 2
    yaw = wall + rng.uniform(-TURN, TURN)
    length, width = rng.uniform(*LENGTHS), rng.uniform(*WIDTHS)
    height = rng.uniform(*HEIGHTS)
    along = rng.uniform(0.35, 0.65)
    # the station on the aisle side of the cell centre: the table between it and the wall,
    # the docked robot's back end well clear of the aisle
    sx = cx - math.cos(yaw) * (width / 2 - 0.3)
    sy = cy - math.sin(yaw) * (width / 2 - 0.3)
    add_station_table(world, (sx, sy), yaw, length, width, height, str(k + 1), along)


def _add_robots(
    world: World, rng: random.Random, names: list[str], models: Mapping[str, RobotModel]
) -> None:
    """At the aisle's sides, where two cells meet (between two stations' ways in), facing
    along it: the middle of the aisle stays free for driving. Spots are drawn without
    replacement; more robots than spots (never with two extra stations) start in the middle."""
    columns = round(world.floor[0] / CELL)
    lo, hi = CELL + SIDE, CELL + AISLE - SIDE
    spots = [(c * CELL, y) for c in range(1, columns) for y in (lo, hi)]
    rng.shuffle(spots)
    for i, name in enumerate(names):
        model = models[name]
        rid = f"{name}_{i + 1}"
        x, y = spots[i] if i < len(spots) else ((i + 0.5) * CELL, CELL + AISLE / 2)
        pose = Pose.from_xyz_yaw(x, y, 0.0, rng.choice((0.0, math.pi)))
        world.add_robot(Robot(rid, rid.replace("_", " "), name, model.capabilities, pose))
        if model.platform is not None:
            add_platform(world, rid, model, f"{rid}_platform", f"{rid} platform")


def _add_parts(world: World, rng: random.Random, models: Mapping[str, RobotModel]) -> None:
    """One or two parts per table, each where every robot model of the floor reaches it."""
    present = sorted({r.model for r in world.robots.values()})
    tables = [s for s in world.surfaces.values() if s.carried_by is None]
    count = 0
    for table in tables:
        for _ in range(rng.randint(1, 2)):
            sx, sy, sz = (round(rng.uniform(*r), 3) for r in (OBJECT_X, OBJECT_Y, OBJECT_Z))
            size = (sx, sy, sz)
            spot = reachable_spot(world, rng, table, size, present, models, DEEP, every=True)
            if spot is None:
                continue
            count += 1
            local = Pose.from_xyz_yaw(spot[0], spot[1], size[2] / 2, math.pi / 2)
            mass = round(rng.uniform(*MASS), 2)
            part = WorldObject(
                f"part{count}", f"part {count}", "part", size, mass, OnSurface(table.id, local)
            )
            world.add_object(part)


def floor_goals(
    layout: Layout,
    count: int,
    seed: int,
    feasible: Callable[[str, str], bool] | None = None,
) -> list[str]:
    """Up to ``count`` goal texts "partK on table J": each a different part to another
    station's table, at most one goal onto each table while there are tables without one (the
    table's room is for the placement sampler), among the (part, table) pairs that
    ``feasible`` accepts (default: all). Parts are drawn from as many tables as there are."""
    world = layout.world
    rng = random.Random(seed)
    tables = sorted(s.id for s in world.surfaces.values() if s.carried_by is None)
    by_table: dict[str, list[str]] = {}
    for oid in sorted(world.objects):
        loc = world.object(oid).location
        if isinstance(loc, OnSurface):
            by_table.setdefault(loc.surface, []).append(oid)
    order = [oid for parts in by_table.values() for oid in rng.sample(parts, len(parts))]
    # one part per table first, the tables in random order
    firsts = rng.sample([p[0] for p in by_table.values()], len(by_table))
    order = firsts + [o for o in order if o not in firsts]
    onto: dict[str, int] = {}
    out: list[str] = []
    for oid in order:
        if len(out) >= count:
            break
        here = world.object(oid).location.surface  # type: ignore[union-attr]
        options = [t for t in tables if t != here and (feasible is None or feasible(oid, t))]
        if not options:
            continue
        least = min(onto.get(t, 0) for t in options)
        target = rng.choice([t for t in options if onto.get(t, 0) == least])
        onto[target] = onto.get(target, 0) + 1
        out.append(f"{oid} on {world.surface(target).label}")
    return out
