"""Worlds and helpers for the serialisation and store tests.

rotor_world(): the bundled rotor_press scenario. worlds(): a hypothesis strategy of random worlds
(stations, robots with or without platforms and tools, tables, obstacles, objects on surfaces or
in grippers). moved_world(step): a deterministic sequence of worlds for the crash tests.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

from hypothesis import strategies as st

import scenarios.loader
from domain.predicates import OFF_STATION
from domain.world.entities import (
    Capabilities,
    InGripper,
    Location,
    Obstacle,
    OnSurface,
    Robot,
    Station,
    Surface,
    WorldObject,
)
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import MODELS

LH = MODELS["little_helper"]  # the real robot model (robots/profiles.py)


def rotor_world() -> World:
    """The bundled rotor_press world (a fresh one each call)."""
    return scenarios.loader.load_world("rotor_press", {"little_helper": LH})


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def side_files(path: Path) -> list[str]:
    """Files SQLite would leave beside ``path`` (journal, WAL, shared memory)."""
    return sorted(p.name for p in path.parent.glob(f"{path.name}-*"))


# random worlds ----------------------------------------------------------------------------------
coords = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)
lengths = st.floats(0.01, 5.0, allow_nan=False, allow_infinity=False)
names = st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), min_size=1, max_size=12)
labels = names.filter(lambda s: s.strip() != "")


@st.composite
def poses(draw: st.DrawFn) -> Pose:
    quat = draw(st.tuples(*[st.floats(-1.0, 1.0)] * 4).filter(lambda q: math.hypot(*q) > 0.1))
    return Pose(draw(st.tuples(coords, coords, coords)), quat)


capabilities = st.builds(
    Capabilities, st.booleans(), st.booleans(), st.sampled_from(["holonomic", "differential"])
)


@st.composite
def worlds(draw: st.DrawFn) -> World:
    world = World(draw(labels))
    world.floor = (draw(lengths), draw(lengths))
    free = labels.filter(lambda s: s != OFF_STATION)  # reserved: a robot at no station
    ids = draw(st.lists(free, min_size=12, max_size=30, unique=True))
    n_st, n_rb, n_sf, n_ob = (draw(st.integers(lo, 3)) for lo in (1, 0, 1, 0))
    stations, ids = ids[:n_st], ids[n_st:]
    for sid in stations:
        world.add_station(Station(sid, draw(labels), draw(poses())))
    robots, ids = ids[:n_rb], ids[n_rb:]
    for rid in robots:
        tool = draw(st.none() | poses())
        station = draw(st.none() | st.sampled_from(stations))
        caps = draw(capabilities)
        world.add_robot(Robot(rid, draw(labels), draw(labels), caps, draw(poses()), station, tool))
    surfaces, ids = ids[:n_sf], ids[n_sf:]
    for sid in surfaces:
        carrier = draw(st.sampled_from([None, *robots]))
        station = draw(st.sampled_from(stations)) if carrier is None else None
        size = (draw(lengths), draw(lengths))
        height = draw(st.floats(0.0, 2.0))
        label, kind, origin = draw(labels), draw(labels), draw(poses())
        world.add_surface(Surface(sid, label, kind, size, height, origin, station, carrier))
    for oid in ids[:n_ob]:
        size3 = (draw(lengths), draw(lengths), draw(lengths))
        world.add_obstacle(Obstacle(oid, draw(labels), size3, draw(poses())))
    free = list(robots)
    for oid in ids[n_ob:]:
        location: Location = OnSurface(draw(st.sampled_from(surfaces)), draw(poses()))
        grab = draw(st.booleans())
        if free and grab:
            location = InGripper(free.pop(draw(st.integers(0, len(free) - 1))), draw(poses()))
        size3 = (draw(lengths), draw(lengths), draw(lengths))
        mass = draw(st.floats(0.001, 50.0))
        world.add_object(WorldObject(oid, draw(labels), draw(labels), size3, mass, location))
    return world


# a deterministic run --------------------------------------------------------------------------
def moved_world(step: int) -> World:
    """The rotor world after ``step`` moves: the robot shuttles boxes between the warehouse
    table, its gripper and its platform, one move per step (step 0 is the scenario)."""
    world = rotor_world()
    boxes = sorted(world.objects)
    for k in range(1, step + 1):
        oid = boxes[k % len(boxes)]
        held = world.held_by("little_helper")
        if held is not None:
            target = "platform" if (k // 2) % 2 else "warehouse_table"
            world.put_on_at(held.id, target, 0.1 + 0.001 * k, 0.2, 0.01 * k)
        else:
            world.grasp(oid, "little_helper", Pose.from_xyz_yaw(0, 0, 0.1 + 0.001 * k))
        world.move_robot("little_helper", Pose.from_xyz_yaw(0.8 + 0.01 * k, 3.0), None)
    return world
