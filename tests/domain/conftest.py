"""Worlds for the domain tests.

rotor_world: the bundled rotor_press scenario (one robot, the Little Helper, with a platform).
yard_world: two robots, three stations, several boxes on several tables, dotted ids::

    warehouse            table.1 "table 1": box.1 "red box", box.2 "blue box"
                         table.2 "table 2": box.3 "green box"
    assembly station     bench "assembly bench": bag.1 "screw bag"
    inspection station   table.3 "inspection table": kit "helper kit"
    (no surface)         dock "charging dock"
    robots               lh "little helper" (carries lh.platform "platform"), pr2 "pr2"
"""

from __future__ import annotations

import pytest

import scenarios.loader
from domain.world.entities import (
    OnSurface,
    Robot,
    Station,
    Surface,
    WorldObject,
)
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import MODELS

LH, PR2 = MODELS["little_helper"], MODELS["pr2"]  # the real robot models (robots/profiles.py)


@pytest.fixture
def rotor_world() -> World:
    return scenarios.loader.load_world("rotor_press", MODELS)


def _table(sid: str, label: str, station: str, kind: str = "table") -> Surface:
    return Surface(sid, label, kind, (1.2, 0.8), 0.75, Pose.from_xyz_yaw(0, 0, 0.75), station)


def _box(oid: str, label: str, on: str, kind: str = "box") -> WorldObject:
    local = OnSurface(on, Pose.from_xyz_yaw(0.3, 0.3, 0.05))
    return WorldObject(oid, label, kind, (0.16, 0.07, 0.1), 1.0, local)


def build_yard() -> World:
    """The yard world of this module's docstring (a fresh one each call)."""
    world = World("yard")
    for sid, label, x in (
        ("warehouse", "warehouse", 1.0),
        ("assembly", "assembly station", 3.0),
        ("inspection", "inspection station", 5.0),
        ("dock", "charging dock", 7.0),
    ):
        world.add_station(Station(sid, label, Pose.from_xyz_yaw(x, 1.0)))
    world.add_robot(Robot("lh", "little helper", "little_helper", LH.capabilities, Pose()))
    world.add_robot(Robot("pr2", "pr2", "pr2", PR2.capabilities, Pose.from_xyz_yaw(1, 0)))
    assert LH.platform is not None
    world.add_surface(
        Surface(
            "lh.platform",
            "platform",
            "platform",
            LH.platform.size,
            0.0,
            LH.platform.origin,
            carried_by="lh",
        )
    )
    world.add_surface(_table("table.1", "table 1", "warehouse"))
    world.add_surface(_table("table.2", "table 2", "warehouse"))
    world.add_surface(_table("bench", "assembly bench", "assembly", kind="bench"))
    world.add_surface(_table("table.3", "inspection table", "inspection"))
    world.add_object(_box("box.1", "red box", "table.1"))
    world.add_object(_box("box.2", "blue box", "table.1"))
    world.add_object(_box("box.3", "green box", "table.2"))
    world.add_object(_box("bag.1", "screw bag", "bench", kind="bag"))
    world.add_object(_box("kit", "helper kit", "table.3", kind="kit"))
    return world


@pytest.fixture
def yard_world() -> World:
    return build_yard()
