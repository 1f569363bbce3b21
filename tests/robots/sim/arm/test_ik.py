"""IK with mink on both robots: reachable poses are reached, limits hold, the base can help."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from sim_worlds import table_world

from domain.world.pose import Pose
from robots.sim.arm.ik import IKSetupError, IKSolver
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import Scene, build_scene

ROBOTS = ["pr2", "little_helper"]


def _scene(robot: str) -> Scene:
    return build_scene(table_world(robot), seed=0)


def _arm_joints(scene: Scene) -> list[str]:
    h = scene.robot("r1")
    return [h.name(j) for j in h.profile.arm_joints]


def _fk(scene: Scene, ik: IKSolver, q: np.ndarray) -> Pose:
    """Tool pose for arm joints ``q`` (k,), everything else as in the scene."""
    d = mujoco.MjData(scene.model)
    d.qpos[:] = scene.data.qpos
    d.qpos[ik.qadr] = q
    mujoco.mj_kinematics(scene.model, d)
    s = scene.model.site(ik.site).id
    return Pose.from_rotation(d.site_xmat[s].reshape(3, 3), d.site_xpos[s])


def _random_q(ik: IKSolver, rng: np.random.Generator) -> np.ndarray:
    lo, hi = ik.bounds[:, 0], ik.bounds[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return rng.uniform(mid - 0.9 * half, mid + 0.9 * half)


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("solver", ["daqp", "clarabel"])
def test_reaches_ten_random_reachable_poses(robot: str, solver: str) -> None:
    scene = _scene(robot)
    ik = IKSolver(scene.model, scene.robot("r1").name(scene.robot("r1").profile.tool_site),
                  _arm_joints(scene), solver=solver)  # fmt: skip
    rng = np.random.default_rng(7)
    pos_err, ori_err = [], []
    for _ in range(10):
        target = _fk(scene, ik, _random_q(ik, rng))
        res = ik.solve(target, scene.data.qpos.copy(), rng=rng)
        assert res.converged
        reached = _fk(scene, ik, res.q)
        pos_err.append(reached.distance(target))
        ori_err.append(reached.angle_to(target))
        lo, hi = ik.bounds[:, 0], ik.bounds[:, 1]
        limited = scene.model.jnt_limited[[scene.model.joint(j).id for j in ik.joints]].astype(bool)
        assert np.all(res.q[limited] >= lo[limited] - 1e-6)
        assert np.all(res.q[limited] <= hi[limited] + 1e-6)
    assert max(pos_err) <= 0.002, pos_err
    assert np.rad2deg(max(ori_err)) <= 1.0, ori_err


@pytest.mark.parametrize("robot", ROBOTS)
def test_solving_leaves_the_simulation_untouched(robot: str) -> None:
    scene = _scene(robot)
    h = scene.robot("r1")
    ik = IKSolver(scene.model, h.name(h.profile.tool_site), _arm_joints(scene))
    before = scene.data.qpos.copy()
    ik.solve(_fk(scene, ik, _random_q(ik, np.random.default_rng(1))), before.copy())
    assert np.array_equal(scene.data.qpos, before)


@pytest.mark.parametrize("robot", ROBOTS)
def test_frozen_joints_do_not_move(robot: str) -> None:
    scene = _scene(robot)
    h = scene.robot("r1")
    ik = IKSolver(scene.model, h.name(h.profile.tool_site), _arm_joints(scene))
    q0 = scene.data.qpos.copy()
    res = ik.solve(_fk(scene, ik, _random_q(ik, np.random.default_rng(2))), q0)
    others = np.setdiff1d(np.arange(scene.model.nq), ik.qadr)
    assert np.allclose(res.qpos[others], q0[others], atol=1e-9)


@pytest.mark.parametrize("robot", ROBOTS)
def test_base_joints_extend_the_reach(robot: str) -> None:
    scene = _scene(robot)
    h = scene.robot("r1")
    tool = h.name(h.profile.tool_site)
    base = [h.name(j) for j in h.profile.base_joints]
    home = Pose(tuple(scene.tool_pose("r1").position), scene.tool_pose("r1").quat)
    far = Pose(tuple(home.t + np.array([1.0, 0.5, 0.0])), home.quat)  # 1.1 m away: arm alone fails
    arm_only = IKSolver(scene.model, tool, _arm_joints(scene), solver="daqp")
    assert not arm_only.solve(far, scene.data.qpos.copy(), restarts=1).converged
    with_base = IKSolver(scene.model, tool, [*base, *_arm_joints(scene)], solver="daqp")
    res = with_base.solve(far, scene.data.qpos.copy())
    assert res.converged and res.position_error <= 0.002
    prim = SimPrimitives(scene, "r1", ik_solver="daqp")
    assert not prim.solve_ik(far).converged
    for free in ("arm+base", "arm+base+torso"):
        res = prim.solve_ik(far, free)
        assert res.converged, free
        assert len(res.q) == len(_arm_joints(scene)) + 3 + (
            free.endswith("torso") and robot == "pr2"
        )


def test_unknown_names_are_reported() -> None:
    scene = _scene("pr2")
    with pytest.raises(IKSetupError, match="not in the model"):
        IKSolver(scene.model, "r1/r_tool", ["r1/no_such_joint"])
    with pytest.raises(IKSetupError, match="unknown QP solver"):
        IKSolver(scene.model, "r1/r_tool", _arm_joints(scene), solver="osqp")
