"""Perception from rendered depth images on both robots: what is seen, where, and on what."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest
from scene_probes import set_arm_joints
from sim_worlds import table_world, table_xy

from domain.world.pose import Pose
from robots.sim.arm.ik import IKSolver
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import Scene, build_scene

ROBOTS = ["pr2", "little_helper"]
BOX = (0.05, 0.05, 0.1)
LONG = (0.12, 0.06, 0.08)


@functools.cache
def _scene(robot: str) -> Scene:
    """'seen' and 'long' in front of the robot, 'hidden' behind a screen (built once)."""
    boxes = {
        "seen": (*table_xy(1.35, 1.0), BOX, 0.3),
        "long": (*table_xy(1.3, 0.75), LONG, 0.3),
        "hidden": (*table_xy(1.6, 1.2), BOX, 0.3),
    }
    screen = {"screen": ((0.04, 0.3, 1.2), (1.5, 1.2))}
    return build_scene(table_world(robot, boxes, obstacles=screen))


def _prims(robot: str, seed: int = 0) -> SimPrimitives:
    return SimPrimitives(_scene(robot), "r1", seed=seed, perception="images")


@pytest.mark.parametrize("robot", ROBOTS)
def test_boxes_in_view_are_fitted_from_pixels_within_a_centimetre(robot: str) -> None:
    prim = _prims(robot)
    seen = {d.object_id: d for d in prim.detect()}
    assert set(seen) == {"seen", "long"}  # 'hidden' has no pixels behind the screen
    for oid, d in seen.items():
        truth = prim.scene.object_pose(oid)
        err = d.pose.distance(truth)
        assert d.surface == "table"
        assert 0.0 < err < 0.01  # from noisy pixels: never exactly the truth
        period = math.pi / 2 if oid == "seen" else math.pi  # 'seen' is square: a quarter turn
        dyaw = (d.pose.yaw - truth.yaw + period / 2) % period - period / 2
        assert abs(math.degrees(dyaw)) < 3.0


def test_the_support_plane_measures_the_table() -> None:
    prim = _prims("pr2")
    prim.detect()
    assert prim.eyes is not None
    est = {e.object_id: e for e in prim.eyes.last}
    assert est["seen"].status == "fitted"
    assert est["seen"].pose is not None
    assert abs(est["seen"].pose.t[2] - (0.75 + BOX[2] / 2)) < 0.005  # on the measured plane


def test_detections_differ_with_the_noise_seed_and_repeat_with_it() -> None:
    a, b, c = (_prims("pr2", seed=s) for s in (0, 0, 1))
    pa, pb, pc = ({d.object_id: d.pose.t for d in p.detect()}["seen"] for p in (a, b, c))
    assert np.array_equal(pa, pb)
    assert not np.array_equal(pa, pc)


def test_a_detection_filtered_by_surface_and_the_estimates_drained_for_the_trace() -> None:
    prim = _prims("little_helper")
    assert prim.detect("platform") == ()
    assert prim.eyes is not None
    rows = [e.to_json() for e in prim.eyes.drain()]
    assert {r["object"] for r in rows} >= {"seen", "long"}
    assert all("xyz" in r for r in rows if r["status"] == "fitted")
    assert prim.eyes.drain() == []


def test_the_robots_see_with_pictures_turned_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """SKILLPLAN_RENDER=off turns off keyframes and video, not the robots' depth cameras."""
    monkeypatch.setenv("SKILLPLAN_RENDER", "off")
    boxes = {"seen": (*table_xy(1.35, 1.0), BOX, 0.3)}
    scene = build_scene(table_world("pr2", boxes))
    prim = SimPrimitives(scene, "r1", perception="images")
    assert [d.object_id for d in prim.detect()] == ["seen"]


def test_asked_again_before_anything_moved_the_cameras_give_the_same_frame() -> None:
    prim = _prims("little_helper", seed=4)
    assert prim.eyes is not None
    first = {d.object_id: d.pose.t for d in prim.detect()}
    again = {d.object_id: d.pose.t for d in prim.detect()}
    assert first.keys() == again.keys() and all(np.array_equal(first[k], again[k]) for k in first)
    assert len(prim.eyes.drain()) == len(prim.eyes.last)  # one frame's estimates in the trace
    qpos, was = prim.data.qpos, float(prim.data.qpos[0])
    qpos[0] += 1e-9  # a joint moved: a new frame, new noise
    try:
        moved = {d.object_id: d.pose.t for d in prim.detect()}
    finally:
        qpos[0] = was
    assert not np.array_equal(moved["seen"], first["seen"])


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_a_view_cut_by_the_robots_own_arm_is_in_part_and_says_so(robot: str) -> None:
    """The gripper put between the camera and a box, beside the line of sight: the part of the
    box behind it is not seen, and the detection says the robot's own body hid it (an arm it
    can move away); with the arm at home the same box is seen whole."""
    world = table_world(robot, {"seen": (*table_xy(1.35, 1.0), BOX, 0.3)})
    prim = SimPrimitives(build_scene(world), "r1", perception="images")
    whole = {d.object_id: d for d in prim.detect()}["seen"]
    assert not whole.partial and not whole.by_self
    d = prim._kinematics()
    mujoco.mj_camlight(prim.model, d)
    eye, box = d.cam_xpos[prim.handle.camera].copy(), prim.scene.object_pose("seen").t
    ik = IKSolver(prim.model, prim.ik.site, prim.arm.joints, orientation_cost=0.0)
    cut = []
    for side in (-0.04, -0.02, 0.02, 0.04):
        res = ik.solve(Pose(tuple(eye + 0.55 * (box - eye) + (0.0, side, 0.0))), prim.data.qpos)
        set_arm_joints(prim.scene, "r1", res.q)
        seen = {x.object_id: x for x in prim.detect()}
        if "seen" in seen and seen["seen"].by_self:
            cut.append(seen["seen"])
    assert cut, "the gripper hid no part of the box"
    assert all(x.partial for x in cut)
