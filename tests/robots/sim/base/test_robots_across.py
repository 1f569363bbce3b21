"""A robot that stands across the only way is named: on the two-room layouts the PR2's drive
between the rooms finds no route, and the plan names the idle Little Helper in the doorway
(the robot recovery moves aside); with the helper out of the doorway there is a route."""

from __future__ import annotations

import pytest

from domain.world.pose import Pose
from robots.profiles import MODELS, get_profile
from robots.sim.base.legs import LegStatus
from robots.sim.base.scene_legs import NavConfig, plan_legs
from robots.sim.world.scene import build_scene
from scenarios.corridors import corridor_layout
from scenarios.layouts import Rejected


@pytest.mark.parametrize("seed", range(6))
def test_the_robot_in_the_doorway_is_named_when_there_is_no_route(seed: int) -> None:
    try:
        world = corridor_layout(seed, MODELS).world
    except Rejected as e:
        pytest.skip(f"rejected: {e}")
    goal = get_profile("pr2").skill.model.base_at(world.station("station_b").pose)
    scene = build_scene(world)
    blocked = plan_legs(scene, "pr2", goal, NavConfig())
    assert blocked.status is LegStatus.NO_ROUTE and blocked.near == "helper"
    aside = world.copy()
    wall_x = next(iter(world.obstacles.values())).pose.position[0]
    ys = (0.8, world.floor[1] - 0.8)  # the first room's middle, away from its station
    y = max(ys, key=lambda v: abs(v - world.station("station_a").pose.position[1]))
    x = wall_x / 2
    aside.move_robot("helper", Pose.from_xyz_yaw(x, y, 0.0, 0.0), None)
    assert plan_legs(build_scene(aside), "pr2", goal, NavConfig()).ok
