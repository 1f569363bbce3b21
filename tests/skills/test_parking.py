"""Parking: a robot is parked off every station where it cuts no way on the floor and where it
can turn in place to leave again."""

from __future__ import annotations

import math
import random

from domain.world.entities import Obstacle, Robot, Station, Surface
from domain.world.model import World
from domain.world.pose import Pose
from planner.execution.session import SKILL_PROFILES
from robots.profiles import MODELS
from scenarios.generators import logistics
from skills import floor
from skills.parking import _around, _same_ways, _views, footprint, parking_poses

GAP = (4.55, 5.45, 3.3)  # x from, x to, y from: the only way between the two halves of the hall


def _hall() -> World:
    """A 10 x 5.5 m hall cut in two by a wall from the floor's bottom edge up to y = 3.3 m, leaving
    a 2.2 m way at the top; a station and table in each half, a Little Helper docked at the right
    one, and a PR2 standing in the way between the halves."""
    w = World("hall")
    w.floor = (10.0, 5.5)
    w.add_obstacle(
        Obstacle("wall", "wall", (0.3, 3.3, 2.0), Pose.from_xyz_yaw(5.0, 1.65, 0.0, 0.0))
    )
    for k, (x, yaw) in enumerate(((1.6, math.pi), (8.4, 0.0)), start=1):
        station = Pose.from_xyz_yaw(x, 2.0, 0.0, yaw)
        w.add_station(Station(f"s{k}", f"s{k}", station))
        corner = station @ Pose.from_xyz_yaw(0.05, 0.6, 0.75, -math.pi / 2)
        w.add_surface(Surface(f"t{k}", f"t{k}", "table", (1.2, 0.6), 0.75, corner, station=f"s{k}"))
    for rid, model, pose, station in (
        (
            "lh",
            "little_helper",
            SKILL_PROFILES["little_helper"].model.base_at(w.station("s2").pose),
            "s2",
        ),
        ("pr2", "pr2", Pose.from_xyz_yaw(5.0, 4.4, 0.0, 0.0), None),
    ):
        m = SKILL_PROFILES[model].model
        w.add_robot(Robot(rid, rid, model, m.capabilities, pose, station))
    return w


def _in_gap(pose: Pose, size: tuple[float, float]) -> bool:
    pts = floor.footprint_points(pose, size)
    return bool(((pts[:, 0] > GAP[0]) & (pts[:, 0] < GAP[1]) & (pts[:, 1] > GAP[2])).any())


def test_a_robot_in_the_only_way_is_parked_out_of_it_with_room_to_turn() -> None:
    world = _hall()
    size = footprint(SKILL_PROFILES["pr2"])
    assert _in_gap(world.robot("pr2").pose, size)  # where it stands now, it cuts the hall in two
    spots = parking_poses(world, "pr2", SKILL_PROFILES)
    assert spots
    static = floor.world_map(world)
    turn = SKILL_PROFILES["pr2"].drive_radius
    for pose in spots:
        assert not _in_gap(pose, size), pose
        assert static.clearance(pose.t[None, :2])[0] >= turn  # it can turn in place to leave
    wide = SKILL_PROFILES["little_helper"].drive_radius
    for pose in spots:  # a Little Helper still gets from one half of the hall to the other
        labels = floor.regions(static.with_rects([floor.Rect.of_base("pr2", pose, size)]), wide)
        cells = labels.labels
        left, right = set(cells[:45].ravel()) - {0}, set(cells[55:].ravel()) - {0}
        assert left & right, pose


def test_a_spot_keeps_the_ways_exactly_when_the_whole_floor_says_so() -> None:
    """Whether a robot standing at a spot keeps the ways is decided near the spot where the
    free cells round it stay connected there; the answer is the one of labelling the whole
    floor again (on the hall and on a floor of docked robots, at spots everywhere)."""
    gen = logistics(6, 6, 2, MODELS, ("little_helper", "pr2", "little_helper"), seed=2)
    floors = [_hall(), gen.world]
    for k, rid in enumerate(sorted(gen.world.robots)[:2]):  # two of them docked at stations
        station = gen.world.stations[sorted(gen.world.stations)[k]]
        model = SKILL_PROFILES[gen.world.robot(rid).model].model
        gen.world.move_robot(rid, model.base_at(station.pose), station.id)
    rng = random.Random(0)
    checked = cut = 0
    for world in floors:
        rid = sorted(world.robots)[-1]
        others = {r: footprint(SKILL_PROFILES[world.robot(r).model]) for r in world.robots if r != rid}  # fmt: skip
        wide = max(SKILL_PROFILES[r.model].drive_radius for r in world.robots.values())
        views = _views(world, others, wide)
        size = footprint(SKILL_PROFILES[world.robot(rid).model])
        for _ in range(60):
            x, y = rng.uniform(0.0, world.floor[0]), rng.uniform(0.0, world.floor[1])
            pose = Pose.from_xyz_yaw(x, y, 0.0, rng.uniform(-math.pi, math.pi))
            there = floor.rect_clear(floor.Rect.of_base(rid, pose, size), views[0].size, wide)
            for view in views:
                after = floor.label(view.free & there, wide)
                whole = _same_ways(
                    [view.before.at(a) for a in view.anchors], [after.at(a) for a in view.anchors]
                )
                assert view.kept(there, _around(there)) == whole, (world.name, pose)
                checked += 1
                cut += not whole
    assert cut > 0 and checked - cut > 0  # both answers came up
