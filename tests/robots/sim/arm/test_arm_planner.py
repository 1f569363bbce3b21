"""OMPL arm planning on both robots: around an obstacle, no contact while executing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from sim_worlds import STATION, down_pose, table_world

from domain.world.pose import Pose
from robots.profiles import get_profile
from robots.sim.arm.planner import SMOOTHSTEP_PEAK, ArmPlanner, PlannerSetupError, time_parameterize
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import build_scene
from skills.primitives import Collision, MotionStatus

ROBOTS = ["pr2", "little_helper"]


def _shoulder_y(robot: str) -> float:
    skill = get_profile(robot).skill
    return skill.shoulder(skill.model.base_at(STATION))[1]


def _wall_scene(robot: str, hits: list[float]) -> tuple[SimPrimitives, float]:
    """A 20 cm high wall on the table in front of the shoulder; arm-wall contacts go to ``hits``."""
    sy = _shoulder_y(robot)
    scene = build_scene(table_world(robot, obstacles={"wall": ((0.2, 0.04, 0.95), (1.35, sy))}))
    wall = scene.model.geom("wall").id
    arm = set(scene.robot("r1").arm_body_ids.tolist())

    def watch(m: mujoco.MjModel, d: mujoco.MjData) -> None:
        for a, b in d.contact.geom:
            other = b if a == wall else a if b == wall else -1
            if other >= 0 and int(m.geom_bodyid[other]) in arm:
                hits.append(d.time)

    return SimPrimitives(scene, "r1", ik_solver="daqp", on_step=watch), sy


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_plans_around_a_wall_without_touching_it(robot: str) -> None:
    hits: list[float] = []
    prim, sy = _wall_scene(robot, hits)
    assert prim.move_arm(down_pose(1.3, sy - 0.2, 0.9)).ok
    goal = prim._ik_goal(down_pose(1.3, sy + 0.2, 0.9))
    assert not isinstance(goal, str), goal
    start = prim.arm.q(prim.data)
    straight = prim.planner._segment_valid(start, prim.planner.unwrap_goal(start, goal), 0.0)
    assert not straight, "the wall must block the straight joint-space path"
    result = prim.move_joints(goal)
    assert result.ok, result
    assert result.planning_time_s < 1.0
    assert hits == []
    assert prim.tool_pose().distance(down_pose(1.3, sy + 0.2, 0.9)) < 0.005


@pytest.mark.parametrize("robot", ROBOTS)
def test_planning_does_not_disturb_the_simulation(robot: str) -> None:
    prim, sy = _wall_scene(robot, [])
    before = (prim.data.qpos.copy(), prim.data.qvel.copy(), prim.data.time)
    goal = prim._ik_goal(down_pose(1.3, sy + 0.2, 0.9))
    assert not isinstance(goal, str)
    prim.checker.sync(prim.data.qpos)
    plan = prim.planner.plan(prim.arm.q(prim.data), goal)
    assert plan.ok
    assert np.array_equal(prim.data.qpos, before[0]) and np.array_equal(prim.data.qvel, before[1])
    assert prim.data.time == before[2]


@pytest.mark.parametrize("robot", ROBOTS)
def test_goal_in_collision_is_refused(robot: str) -> None:
    prim, _ = _wall_scene(robot, [])
    prim.checker.sync(prim.data.qpos)
    inside = prim._ik_goal(down_pose(1.3, 1.0, 0.70))  # tool 5 cm under the table top
    assert isinstance(inside, str)
    result = prim.move_arm(down_pose(1.3, 1.0, 0.70))
    assert result.status is MotionStatus.NO_IK


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_attached_box_is_collision_checked(robot: str) -> None:
    boxes = {"box1": (0.1, 0.1, (0.05, 0.05, 0.1), 0.5)}
    prim = SimPrimitives(build_scene(table_world(robot, boxes)), "r1", ik_solver="daqp")
    assert prim.move_arm(down_pose(1.3, 1.0, 0.9)).ok
    q = prim.arm.q(prim.data)
    prim.checker.sync(prim.data.qpos)
    assert prim.checker.is_valid(q)
    # the box held 20 cm below the tool (tool at 0.9 m) would sit 5 cm deep in the table
    prim.attach("box1", Pose((0.0, 0.0, 0.2)), (0.05, 0.05, 0.1))
    pairs = prim.checker.colliding_pairs(q)
    assert ("box1", "table") in pairs or ("table", "box1") in pairs
    prim.attach("box1", Pose((0.0, 0.0, 0.0)), (0.05, 0.05, 0.1))  # between the fingers: fine
    assert prim.checker.is_valid(q)
    prim.detach()
    assert prim.checker.is_valid(q)


def test_time_parameterization_respects_velocity_limits() -> None:
    rng = np.random.default_rng(0)
    path = rng.uniform(-1, 1, (6, 7))
    vmax = np.array([1.0, 2.0, 1.5, 1.0, 3.0, 3.0, 3.0])
    traj = time_parameterize(path, vmax, speed=0.5)
    ts = np.linspace(0, traj.duration, 4000)
    q = np.array([traj.sample(t) for t in ts])
    v = np.abs(np.diff(q, axis=0)) / np.diff(ts)[:, None]
    assert np.all(v.max(axis=0) <= 0.5 * vmax * 1.01)
    assert np.allclose(traj.sample(0.0), path[0]) and np.allclose(traj.sample(1e9), path[-1])
    assert SMOOTHSTEP_PEAK == 1.5


def test_unknown_planner_is_refused() -> None:
    prim, _ = _wall_scene("pr2", [])
    with pytest.raises(PlannerSetupError, match="rrtconnect"):
        ArmPlanner(prim.checker, planner="prm")


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_named_postures(robot: str) -> None:
    prim = SimPrimitives(build_scene(table_world(robot)), "r1", ik_solver="daqp")
    profile = prim.handle.profile
    for posture in ("transport", "home"):
        result = prim.move_arm_posture(posture)
        assert result.ok, (posture, result)
        q = prim.arm.q(prim.data)
        goal = prim.planner.unwrap_goal(q, np.asarray(profile.arm_posture(posture)))
        assert np.max(np.abs(q - goal)) < 0.02


@pytest.mark.parametrize("robot", ROBOTS)
def test_self_collisions_are_detected(robot: str) -> None:
    prim = SimPrimitives(build_scene(table_world(robot)), "r1", ik_solver="daqp")
    cc = prim.checker
    cc.sync(prim.data.qpos)
    rng = np.random.default_rng(0)
    found: set[tuple[str, str]] = set()
    for _ in range(400):
        q = rng.uniform(cc.bounds[:, 0], cc.bounds[:, 1])
        found |= {
            p for p in cc.colliding_pairs(q) if p[0].startswith("r1/") and p[1].startswith("r1/")
        }
    # e.g. the gripper against the base, torso or deck: links far apart in the chain
    assert found, "no self-collision in 400 random configurations"
    assert cc.is_valid(np.asarray(prim.handle.profile.arm_posture("home")))


@pytest.mark.parametrize("robot", ROBOTS)
def test_an_end_in_collision_is_said_as_a_value(robot: str) -> None:
    prim = SimPrimitives(build_scene(table_world(robot)), "r1", ik_solver="daqp")
    cc = prim.checker
    cc.sync(prim.data.qpos)
    rng = np.random.default_rng(0)
    bad = next(
        q
        for q in (rng.uniform(cc.bounds[:, 0], cc.bounds[:, 1]) for _ in range(400))
        if cc.colliding_pairs(q, 2e-3)
    )
    home = np.asarray(prim.handle.profile.arm_posture("home"))
    start, goal = prim.planner.plan(bad, home), prim.planner.plan(home, bad)
    assert not start.ok and start.collision is Collision.START
    assert not goal.ok and goal.collision is Collision.GOAL
    assert prim.planner.plan(home, home).collision is None
