"""The floor map's checks of a base's footprint along straight legs, as navigation and the route
estimates use them: batched over many poses, they give the numbers the one-pose check gives."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domain.world.pose import Pose
from robots.sim.base import map as nav_map
from skills.floor import FloorMap, Rect

FOOTPRINT = (0.6, 0.5)  # [m] length, width
RADIUS = math.hypot(0.3, 0.25) + 0.05  # [m] swept turning in place, margin included


def _random_map(rng: np.random.Generator, n: int) -> FloorMap:
    rects = tuple(
        Rect(f"r{k}", *rng.uniform(0.0, 8.0, 2), rng.uniform(-3, 3), *rng.uniform(0.05, 1.0, 2))
        for k in range(n)
    )
    return FloorMap((8.0, 8.0), rects)


@pytest.mark.parametrize("n_rects", [0, 3, 40])
def test_footprints_at_many_positions_have_each_the_clearance_of_the_one_pose_check(
    n_rects: int,
) -> None:
    rng = np.random.default_rng(n_rects)
    fmap = _random_map(rng, n_rects)
    for _ in range(20):
        xy = rng.uniform(0.0, 8.0, (int(rng.integers(1, 30)), 2))
        yaw = float(rng.uniform(-math.pi, math.pi))
        batched = nav_map.footprints_clearance(fmap, xy, yaw, FOOTPRINT)
        one_by_one = [
            nav_map.footprint_clearance(fmap, Pose.from_xyz_yaw(x, y, 0.0, yaw), FOOTPRINT)
            for x, y in xy
        ]
        assert batched.tolist() == one_by_one  # equal, not close


def test_a_map_cut_down_to_the_rectangles_near_some_points_compares_their_clearance_the_same() -> (
    None
):
    rng = np.random.default_rng(7)
    fmap = _random_map(rng, 60)
    for _ in range(50):
        xy = rng.uniform(0.0, 8.0, (10, 2)) * rng.uniform(0.05, 1.0)
        reach = float(rng.uniform(0.0, 1.0))
        near = nav_map.within(fmap, xy, reach)
        assert len(near.rects) <= len(fmap.rects)
        full, cut = fmap.clearance(xy), near.clearance(xy)
        assert ((full < reach) == (cut < reach)).all()
        assert np.array_equal(full[full < reach], cut[full < reach])


def test_a_leg_is_free_up_to_a_table_across_it_and_not_past_its_edge() -> None:
    # the table's near edge is at x = 3.0; the base's front reaches 0.3 m ahead of its centre
    fmap = FloorMap((10.0, 10.0), (Rect("table", 3.5, 5.0, 0.0, 0.5, 2.0),))
    start = Pose.from_xyz_yaw(1.0, 5.0, 0.0, 0.0)
    clear_to = Pose.from_xyz_yaw(2.6, 5.0, 0.0, 0.0)
    past = Pose.from_xyz_yaw(2.8, 5.0, 0.0, 0.0)
    assert nav_map.leg_is_free(fmap, start, clear_to, FOOTPRINT, 0.05)
    assert not nav_map.leg_is_free(fmap, start, past, FOOTPRINT, 0.05)
    assert not nav_map.leg_is_free(fmap, past, start, FOOTPRINT, 0.05)
    assert nav_map.leg_is_free(fmap, past, start, FOOTPRINT, 0.05, from_contact=True)


def test_out_of_a_docking_pose_the_leg_ends_at_the_nearest_point_with_room_to_turn() -> None:
    fmap = FloorMap((10.0, 10.0), (Rect("table", 5.0, 5.0, 0.0, 0.5, 1.0),))
    docked = Pose.from_xyz_yaw(4.1, 5.0, 0.0, 0.0)  # facing the table, its front 10 cm off
    out = nav_map.leg_point(fmap, docked, -1.0, RADIUS, FOOTPRINT, 0.05)
    assert out is not None and out.yaw == pytest.approx(docked.yaw)
    room = fmap.clearance(out.t[None, :2])[0]
    assert RADIUS <= room < RADIUS + 0.05 + 1e-9  # 5 cm nearer has no room
    assert out.position[0] < docked.position[0] and out.position[1] == pytest.approx(5.0)


def test_a_base_stopped_along_a_table_turns_in_place_for_a_short_way_out() -> None:
    # a Little Helper's footprint (1.2 x 0.72 m) stopped along a table's edge, 3 cm short of
    # room to turn: straight along its heading the way out passes the table's end (1.7 m);
    # turned a little, it backs away from the table (on a generated floor of six robots,
    # seed 9, one backed 1.6 m along a table before it drove on)
    footprint, radius = (1.2, 0.72), math.hypot(0.6, 0.36) + 0.05
    fmap = FloorMap((10.0, 10.0), (Rect("table", 5.0, 6.0, 0.0, 1.5, 0.4),))
    along = Pose.from_xyz_yaw(5.0, 5.6 - 0.73, 0.0, 0.0)
    straight = nav_map.leg_point(fmap, along, -1.0, radius, footprint, 0.05, from_contact=True)
    assert straight is not None and straight.distance(along) > 1.5
    out = nav_map.departure(fmap, along, radius, footprint)
    assert out is not None and out.pose.distance(along) <= nav_map.SHORT_DEPARTURE_M
    turn = math.remainder(out.pose.yaw - along.yaw, 2 * math.pi)
    assert 0.0 < abs(turn) <= math.pi / 2
    assert fmap.clearance(out.pose.t[None, :2])[0] >= radius
    for k in range(11):  # the footprint keeps clear of the table all through the turn
        turned = Pose.from_xyz_yaw(5.0, 5.6 - 0.73, 0.0, along.yaw + turn * k / 10)
        assert nav_map.footprint_clearance(fmap, turned, footprint) > 0.0
    docked = Pose.from_xyz_yaw(5.0, 5.6 - 0.65, 0.0, math.pi / 2)  # facing it: backs straight out
    out = nav_map.departure(fmap, docked, radius, footprint)
    assert out is not None and out.pose.yaw == pytest.approx(docked.yaw) and out.sign == -1.0


def test_straight_lines_ruled_out_by_the_clearance_grid_are_those_the_exact_check_rules_out() -> (
    None
):
    rng = np.random.default_rng(11)
    for n in (5, 30):
        fmap = _random_map(rng, n)
        for _ in range(30):
            a = rng.uniform(0.0, 8.0, 2)
            ends = list(rng.uniform(0.0, 8.0, (8, 2)))
            radius = float(rng.uniform(0.1, 0.6))
            exact = nav_map.segments_free(fmap, a, ends, radius)
            assert nav_map.segments_free(fmap, a, ends, radius, 0.1) == exact
            assert exact == [nav_map.segment_free(fmap, a, b, radius) for b in ends]
