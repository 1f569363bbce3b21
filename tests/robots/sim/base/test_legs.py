"""The one leg planner of navigation and the route estimates: routes stop to turn at every sharp
bend, a goal with room is docked along its heading, and where there is no way the plan says
where (navigation) or assumes the straight one (a duration estimate)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from domain.world.pose import Pose
from robots.sim.base import legs
from robots.sim.base.legs import Leg, LegStatus, route_legs
from skills.floor import FloorMap, Rect

FOOTPRINT = (0.6, 0.5)  # [m] length, width
RADIUS = math.hypot(0.3, 0.25) + legs.MARGIN  # [m] swept turning in place, margin included


def _floor(*rects: Rect) -> FloorMap:
    return FloorMap((10.0, 10.0), rects)


def test_a_route_stops_to_turn_at_every_sharp_bend() -> None:
    route = [np.array(p, dtype=float) for p in ((0, 0), (2, 0), (2.5, 0.2), (2.5, 2), (4, 2))]
    out = route_legs(route)
    assert [len(leg.points) for leg in out] == [3, 2, 2]  # the gentle bend is driven through
    assert [leg.stop for leg in out] == [True, True, False]
    assert all(np.allclose(a.points[-1], b.points[0]) for a, b in itertools.pairwise(out))


def test_a_leg_driven_in_reverse_faces_against_it() -> None:
    leg = Leg(np.array([[0.0, 0.0], [1.0, 0.0]]), -1.0, final=False)
    assert leg.length == pytest.approx(1.0)
    assert abs(math.remainder(leg.heading(end=False) - math.pi, 2 * math.pi)) < 1e-9


def test_a_goal_in_the_open_is_docked_straight_along_its_heading() -> None:
    start = Pose.from_xyz_yaw(2.0, 2.0, 0.0, 0.0)
    goal = Pose.from_xyz_yaw(7.0, 6.0, 0.0, math.pi / 2)
    plan = legs.plan(_floor(), start, goal, RADIUS, FOOTPRINT)
    assert plan.ok and plan.detail == ""
    last = plan.legs[-1]
    assert last.final and np.allclose(last.points[-1], goal.t[:2])
    assert last.length >= legs.APPROACH - 1e-9
    assert abs(math.remainder(last.heading(end=True) - goal.yaw, 2 * math.pi)) < 1e-6
    assert not any(leg.final for leg in plan.legs[:-1])


def test_a_goal_inside_a_table_has_no_way_and_names_the_table() -> None:
    fmap = _floor(Rect("table", 7.0, 6.0, 0.0, 0.5, 0.5))
    start = Pose.from_xyz_yaw(2.0, 2.0, 0.0, 0.0)
    goal = Pose.from_xyz_yaw(7.0, 6.0, 0.0, 0.0)
    plan = legs.plan(fmap, start, goal, RADIUS, FOOTPRINT)
    assert plan.status is LegStatus.NO_ROOM_AT_GOAL and not plan.legs
    assert plan.detail == "no room to reach the goal (near 'table')"


def test_a_start_boxed_in_has_no_way_out() -> None:
    box = [
        Rect(f"wall{k}", x, y, 0.0, hx, hy)
        for k, (x, y, hx, hy) in enumerate(
            (
                (2.0, 2.4, 0.5, 0.05),
                (2.0, 1.6, 0.5, 0.05),
                (1.6, 2.0, 0.05, 0.5),
                (2.4, 2.0, 0.05, 0.5),
            )
        )
    ]
    start = Pose.from_xyz_yaw(2.0, 2.0, 0.0, 0.0)
    plan = legs.plan(_floor(*box), start, Pose.from_xyz_yaw(7.0, 6.0, 0.0, 0.0), RADIUS, FOOTPRINT)
    assert plan.status is LegStatus.NO_ROOM_AT_START
    assert "near 'wall" in plan.detail


def test_a_wall_across_the_floor_leaves_no_route_but_an_estimate_assumes_the_straight_way() -> None:
    fmap = _floor(Rect("wall", 5.0, 5.0, 0.0, 0.1, 5.0))
    start = Pose.from_xyz_yaw(2.0, 5.0, 0.0, 0.0)
    goal = Pose.from_xyz_yaw(8.0, 5.0, 0.0, 0.0)
    strict = legs.plan(fmap, start, goal, RADIUS, FOOTPRINT)
    assert strict.status is LegStatus.NO_ROUTE and strict.detail == "no free route on the floor map"
    assumed = legs.plan(fmap, start, goal, RADIUS, FOOTPRINT, assume_straight=True)
    assert assumed.ok
    assert assumed.length == pytest.approx(goal.distance(start))
    assert np.allclose(assumed.legs[-1].points[-1], goal.t[:2])
