"""Turning the camera: the PR2's head pan and tilt put a point on its camera's optical axis, within
the joint ranges and clear of the arm; the Little Helper's mast camera is fixed."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from domain.world.pose import Pose
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.session import open_session
from robots.sim.primitives import SimPrimitives
from robots.sim.sensing.gaze import TOLERANCE, aim, bearing
from skills.faults import FaultPlan
from skills.primitives import ViewStatus


def _prims(robot: str | None = None) -> tuple[SimPrimitives, Pose]:
    """The robot docked at edge_of_view's bench, and the bench's corner frame."""
    session = open_session("edge_of_view", robot)
    backend = make_backend(
        "sim", session.world.copy(), session.profiles, BackendOptions(FaultPlan())
    )
    rid = next(iter(session.world.robots))
    return backend.primitives(rid), session.world.surface_pose("bench")  # type: ignore[return-value]


def test_the_pr2_camera_turns_on_its_head_joints_the_little_helpers_is_fixed() -> None:
    pr2, _ = _prims()
    names = {
        pr2.model.joint(j).name
        for j in range(pr2.model.njnt)
        if pr2.model.jnt_qposadr[j] in pr2.gaze.qadr
    }
    assert names == {"pr2/head_pan_joint", "pr2/head_tilt_joint"}
    lh, _ = _prims("little_helper")
    assert lh.gaze.fixed


@pytest.mark.parametrize(
    "local",
    [(1.3, 0.5, 0.0), (0.05, 0.05, 0.0), (0.7, 0.3, 0.3), (0.7, 2.0, -0.72)],
    ids=["far right", "near left", "above the bench", "floor beyond it"],
)
def test_aim_puts_the_point_on_the_optical_axis_within_the_joint_ranges(
    local: tuple[float, float, float],
) -> None:
    prims, bench = _prims()
    point = (bench @ Pose(local)).t
    d = mujoco.MjData(prims.model)
    d.qpos[:] = before = prims.data.qpos.copy()
    q = aim(prims.model, d, prims.gaze, point)
    assert np.max(np.abs(bearing(d, prims.gaze.camera, point))) < TOLERANCE
    assert np.all(q >= prims.gaze.ranges[:, 0]) and np.all(q <= prims.gaze.ranges[:, 1])
    assert np.array_equal(d.qpos[prims.gaze.qadr], q)
    assert np.array_equal(prims.data.qpos, before)  # a scratch solve: the simulation untouched


def test_a_point_beyond_the_tilt_range_is_aimed_at_the_range_limit() -> None:
    prims, _ = _prims()
    d = mujoco.MjData(prims.model)
    d.qpos[:] = prims.data.qpos
    overhead = prims.base_pose() @ Pose((0.05, 0.0, 3.0))  # nearly straight up
    q = aim(prims.model, d, prims.gaze, overhead.t)
    tilt = list(prims.gaze.qadr).index(prims.model.joint("pr2/head_tilt_joint").qposadr[0])
    assert q[tilt] == pytest.approx(prims.gaze.ranges[tilt, 0])
    assert np.max(np.abs(bearing(d, prims.gaze.camera, overhead.t))) > 0.1


@pytest.mark.sim
def test_look_at_stops_the_head_short_of_the_arm_and_sees_after_the_arm_went_home() -> None:
    prims, bench = _prims()
    corner = bench @ Pose((0.05, 0.05, 0.0))  # near left: down and left, past the carried arm
    assert prims.move_arm_posture("transport").ok
    assert not prims.in_view(corner)
    assert prims.look_at(corner) is ViewStatus.BLOCKED
    head = {
        int(prims.model.jnt_bodyid[j])
        for j in range(prims.model.njnt)
        if prims.model.jnt_qposadr[j] in prims.gaze.qadr
    }
    arm = set(prims.handle.arm_body_ids.tolist())
    d, m = prims.data, prims.model
    touching = [
        c
        for c in d.contact[: d.ncon]
        if {int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])} & head
        and {int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])} & arm
    ]
    assert not touching
    assert prims.move_arm_posture("home").ok
    assert prims.look_at(corner) is ViewStatus.IN_VIEW
    assert prims.in_view(corner)


def test_a_fixed_camera_does_not_move_and_says_out_of_view() -> None:
    lh, bench = _prims("little_helper")
    before = lh.data.time
    assert lh.look_at(bench @ Pose((0.05, 0.05, 0.0))) is ViewStatus.OUT_OF_VIEW
    assert lh.data.time == before  # nothing to turn: no physics step
