"""Route estimates for planning: cached per layout, and a changed layout is a new estimate."""

from __future__ import annotations

import math
from dataclasses import replace

from worlds import two_robot_world

from domain.world.entities import Obstacle
from domain.world.pose import Pose
from robots.profiles import get_profile
from robots.sim.base import routes

LH = get_profile("little_helper")
START = Pose.from_xyz_yaw(1.5, 5.0, 0.0, 0.0)
GOAL = Pose.from_xyz_yaw(8.5, 5.0, 0.0, 0.0)


def test_a_pillar_put_in_the_way_of_the_same_world_lengthens_the_drive() -> None:
    world = two_robot_world()
    open_floor = routes.estimate(world, LH, START, GOAL)
    assert open_floor.length == routes.estimate(world, LH, START, GOAL).length
    world.add_obstacle(Obstacle("pillar", "pillar", (0.6, 0.6, 2.0), Pose((5.0, 5.0, 0.0))))
    round_it = routes.estimate(world, LH, START, GOAL)
    assert round_it.length > open_floor.length + 0.1
    assert round_it.time_s > open_floor.time_s


def test_a_pillar_moved_out_of_the_way_gives_the_open_floors_drive_again() -> None:
    world = two_robot_world()
    pillar = Obstacle("pillar", "pillar", (0.6, 0.6, 2.0), Pose((5.0, 5.0, 0.0)))
    world.add_obstacle(pillar)
    blocked = routes.estimate(world, LH, START, GOAL)
    world.obstacles["pillar"] = replace(pillar, pose=Pose((5.0, 7.5, 0.0)))
    moved = routes.estimate(world, LH, START, GOAL)
    assert moved.length < blocked.length - 0.1
    assert math.isclose(moved.length, routes.estimate(two_robot_world(), LH, START, GOAL).length)


def test_a_copy_of_a_world_has_the_estimates_of_the_original() -> None:
    world = two_robot_world()
    here = routes.estimate(world, LH, START, GOAL)
    assert routes.estimate(world.copy(), LH, START, GOAL) is here  # one layout, one estimate
