"""TFF-style Cartesian motions on both robots: stop on contact, distance, stall and timeout."""

from __future__ import annotations

import numpy as np
import pytest
from sim_worlds import down_pose, lowest_point, table_world

from robots.sim.arm.gripper import finger_contacts
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import build_scene
from skills.primitives import StopReason

ROBOTS = ["pr2", "little_helper"]
TABLE_TOP = 0.75


def _above_table(robot: str, height: float = 0.9) -> SimPrimitives:
    prim = SimPrimitives(build_scene(table_world(robot)), "r1", ik_solver="daqp")
    assert prim.move_arm(down_pose(1.3, 1.0, height)).ok
    return prim


def _finger_bottom(prim: SimPrimitives) -> float:
    geoms = sorted(prim.grip.left_pads | prim.grip.right_pads)
    return lowest_point(prim.model, prim.data, geoms)


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_move_down_until_contact_stops_at_the_table(robot: str) -> None:
    prim = _above_table(robot)
    prim.close_gripper(10.0)
    res = prim.cartesian_move((0, 0, -1), speed=0.03, max_distance=0.3, stop_force=8.0)
    assert res.stop is StopReason.CONTACT
    assert res.force >= 8.0
    assert abs(_finger_bottom(prim) - TABLE_TOP) <= 0.005
    # the arm stops pushing: the force relaxes instead of building up
    for _ in range(250):
        prim.step()
    f = prim.sensor.world_force(prim.data)
    assert np.linalg.norm(f) < 60.0


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_free_motion_stops_after_the_distance(robot: str) -> None:
    prim = _above_table(robot)
    start = prim.tool_pose()
    res = prim.cartesian_move((1, 0, 0), frame="world", speed=0.05, max_distance=0.05)
    assert res.stop is StopReason.DISTANCE
    assert res.distance == pytest.approx(0.05, abs=0.002)
    moved = prim.tool_pose().t - start.t
    assert moved[0] == pytest.approx(0.05, abs=0.003)
    assert np.linalg.norm(moved[1:]) < 0.003
    assert prim.tool_pose().angle_to(start) < np.deg2rad(1.0)


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_tool_frame_direction(robot: str) -> None:
    prim = _above_table(robot)
    start = prim.tool_pose()
    res = prim.cartesian_move((0, 0, 1), frame="tool", speed=0.05, max_distance=0.04)
    assert res.stop is StopReason.DISTANCE
    assert prim.tool_pose().t[2] == pytest.approx(start.t[2] - 0.04, abs=0.003)  # tool z is down


@pytest.mark.sim
def test_stall_and_timeout() -> None:
    prim = _above_table("little_helper")
    prim.close_gripper(10.0)
    res = prim.cartesian_move((0, 0, -1), speed=0.03, max_distance=0.3, stop_speed=0.005)
    assert res.stop is StopReason.STALLED
    assert abs(_finger_bottom(prim) - TABLE_TOP) <= 0.01
    res = prim.cartesian_move((0, 0, 1), speed=0.001, max_distance=0.1, timeout_s=0.3)
    assert res.stop is StopReason.TIMEOUT
    assert 0.0 <= res.distance < 0.002


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_force_mode_presses_with_the_asked_force(robot: str) -> None:
    prim = _above_table(robot, height=0.8)
    prim.close_gripper(10.0)
    res = prim.press((0, 0, -1), 15.0, max_distance=0.2)
    assert res.stop is StopReason.CONTACT
    assert res.force == pytest.approx(15.0, rel=0.1)
    assert abs(_finger_bottom(prim) - TABLE_TOP) <= 0.005
    for _ in range(100):  # keeps pressing after the stop: the fingertips stay on the table
        prim.step()
    assert min(finger_contacts(prim.model, prim.data, prim.grip)) > 0
