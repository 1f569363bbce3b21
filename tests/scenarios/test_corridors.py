"""The two-room layouts: each passes the load-time checks, has one doorway in the wall between
the rooms and the idle Little Helper standing in it, and plans the PR2's carry through it."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.session import ROUTES, SKILL_PROFILES
from planner.planning import plan
from robots.profiles import MODELS
from scenarios.corridors import GOAL, corridor_layout
from scenarios.layouts import Rejected


@pytest.mark.parametrize("seed", range(10))
def test_the_helper_stands_in_the_doorway_of_the_wall(seed: int) -> None:
    try:
        layout = corridor_layout(seed, MODELS)
    except Rejected as e:
        pytest.skip(f"rejected: {e}")  # the checks refuse it: never silently fixed
    world = layout.world
    low, high = sorted(world.obstacles.values(), key=lambda o: o.pose.position[1])
    door = (low.pose.position[1] + low.size[1] / 2, high.pose.position[1] - high.size[1] / 2)
    x, y = world.robot("helper").pose.position[:2]
    assert low.pose.position[0] == pytest.approx(x) and door[0] < y < door[1]
    assert world.robot("pr2").station == "station_a" and world.robot("helper").station is None
    result = plan(world, parse_goal(GOAL, world), SKILL_PROFILES, routes=ROUTES, robots=["pr2"])
    assert result.solved and [c.skill for c in result.calls] == [
        "pick",
        "drive_to_station",
        "place",
    ]


def test_most_seeds_make_a_layout() -> None:
    made = 0
    for seed in range(20):
        try:
            corridor_layout(seed, MODELS)
            made += 1
        except Rejected:
            pass
    assert made >= 15
