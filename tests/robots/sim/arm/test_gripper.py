"""Gripper on both robots: width, force-limited closing, holding a lifted box by friction."""

from __future__ import annotations

import pytest
from sim_worlds import down_pose, table_world, table_xy

from domain.world.pose import Pose
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import build_scene
from skills.primitives import StopReason

ROBOTS = ["pr2", "little_helper"]
HEIGHT = 0.65  # table top [m]: low enough for the PR2 (torso down) to lift 0.2 m top-down
SIZE = (0.05, 0.05, 0.1)


def _grasped(robot: str, mass: float) -> tuple[SimPrimitives, Pose]:
    """Box at (1.3, 0.9), grasped top-down at its centre; returns the box-in-tool pose."""
    world = table_world(robot, {"box": (*table_xy(1.3, 0.9), SIZE, mass)}, height=HEIGHT)
    prim = SimPrimitives(build_scene(world), "r1", ik_solver="daqp")
    assert prim.open_gripper().width == pytest.approx(prim.grip.max_width, abs=1e-3)
    box = prim.scene.object_pose("box")
    assert prim.move_arm(down_pose(1.3, 0.9, box.t[2] + 0.13)).ok
    down = prim.cartesian_move((0, 0, -1), speed=0.05, max_distance=0.13, stop_force=10.0)
    assert down.stop is StopReason.DISTANCE
    state = prim.close_gripper(prim.handle.profile.skill.grip_force)
    assert state.holding, state
    assert state.width == pytest.approx(SIZE[1], abs=0.003)
    return prim, prim.tool_pose().inverse() @ prim.scene.object_pose("box")


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("mass", [0.2, 1.5])
def test_box_lifted_and_held_for_three_seconds_without_slip(robot: str, mass: float) -> None:
    prim, grasp = _grasped(robot, mass)
    z0 = prim.scene.object_pose("box").t[2]
    lift = prim.cartesian_move((0, 0, 1), speed=0.1, max_distance=0.2)
    assert lift.stop is StopReason.DISTANCE
    for _ in range(int(3.0 / prim.model.opt.timestep)):
        prim.step()
    box = prim.scene.object_pose("box")
    held = prim.tool_pose().inverse() @ box
    slip = held.distance(grasp)
    assert slip < 0.005, f"slip {slip * 1000:.2f} mm"
    assert box.t[2] - z0 == pytest.approx(0.2, abs=0.01)
    assert prim.gripper_state().holding


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_closing_on_nothing_is_not_holding(robot: str) -> None:
    prim = SimPrimitives(build_scene(table_world(robot)), "r1", ik_solver="daqp")
    state = prim.close_gripper(20.0)
    assert not state.holding
    assert state.width == pytest.approx(prim.grip.min_width, abs=0.002)
    state = prim.open_gripper(0.04)
    assert state.width == pytest.approx(0.04, abs=0.001)
    assert not state.holding


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_released_box_stays_on_the_table(robot: str) -> None:
    prim, _ = _grasped(robot, 0.5)
    state = prim.open_gripper()
    assert not state.holding
    up = prim.cartesian_move((0, 0, 1), speed=0.1, max_distance=0.1)
    assert up.stop is StopReason.DISTANCE
    assert prim.scene.object_pose("box").t[2] == pytest.approx(HEIGHT + SIZE[2] / 2, abs=0.003)
