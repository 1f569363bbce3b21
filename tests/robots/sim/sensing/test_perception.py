"""Perception on both robots: what the camera sees, what is occluded or out of view, noise."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scene_probes import set_arm_joints
from sim_worlds import table_world, table_xy

from domain.world.entities import OnSurface, Surface, WorldObject
from domain.world.pose import Pose
from robots.profiles import get_profile
from robots.sim.arm.ik import IKSolver
from robots.sim.primitives import SimPrimitives
from robots.sim.sensing.perception import GEOM_GROUPS, SIGMA_POS, Camera, in_view
from robots.sim.world.scene import build_scene

ROBOTS = ["pr2", "little_helper"]
BOX = (0.05, 0.05, 0.1)


def _prims(robot: str, seed: int = 0) -> SimPrimitives:
    """Boxes: 'seen' in front, 'hidden' behind a screen, 'aside' on a side table beside the
    robot (80 deg off the cameras' forward view)."""
    boxes = {"seen": (*table_xy(1.35, 1.0), BOX, 0.3), "hidden": (*table_xy(1.6, 1.2), BOX, 0.3)}
    screen = {"screen": ((0.04, 0.3, 1.2), (1.5, 1.2))}
    world = table_world(robot, boxes, obstacles=screen)
    side = Pose.from_xyz_yaw(0.3, 2.0, 0.75)
    world.add_surface(Surface("side", "side table", "table", (0.4, 0.4), 0.75, side, station="st"))
    on_side = OnSurface("side", Pose((0.2, 0.2, BOX[2] / 2)))
    world.add_object(WorldObject("aside", "aside", "box", BOX, 0.3, on_side))
    return SimPrimitives(build_scene(world), "r1", seed=seed)


@pytest.mark.parametrize("robot", ROBOTS)
def test_sees_the_object_in_view_and_misses_occluded_and_out_of_view(robot: str) -> None:
    prim = _prims(robot)
    seen = {d.object_id: d for d in prim.detect()}
    assert set(seen) == {"seen"}
    d = seen["seen"]
    assert d.surface == "table"
    truth = prim.scene.object_pose("seen")
    assert d.pose.distance(truth) < 5 * SIGMA_POS * np.sqrt(3)
    assert d.pose.angle_to(truth) < np.deg2rad(3.0)
    # why the others are missed: 'hidden' is inside the frustum but occluded, 'aside' is outside
    kin = prim._kinematics()
    mujoco.mj_camlight(prim.model, kin)
    cam = Camera(prim.handle.camera)
    hidden, aside = prim.scene.object_pose("hidden").t, prim.scene.object_pose("aside").t
    assert in_view(prim.model, kin, cam, hidden)
    assert not in_view(prim.model, kin, cam, aside)


@pytest.mark.sim
@pytest.mark.parametrize("robot", ROBOTS)
def test_own_arm_does_not_occlude(robot: str) -> None:
    prim = _prims(robot)
    h = prim.handle
    d = prim._kinematics()
    mujoco.mj_camlight(prim.model, d)
    eye, box = d.cam_xpos[h.camera].copy(), prim.scene.object_pose("seen").t
    # put the closed gripper into the line of sight, part of the way from the camera to the box
    prim.close_gripper(20.0)
    ik = IKSolver(prim.model, prim.ik.site, prim.arm.joints, orientation_cost=0.0)
    u = (box - eye) / np.linalg.norm(box - eye)
    blocked = False
    for frac, dz in ((0.6, 0.0), (0.6, 0.01), (0.5, -0.01), (0.7, 0.01)):
        res = ik.solve(Pose(tuple(eye + frac * (box - eye) + (0, 0, dz))), prim.data.qpos.copy())
        set_arm_joints(prim.scene, "r1", res.q)
        d = prim._kinematics()
        hit = np.zeros(1, dtype=np.int32)
        mujoco.mj_ray(prim.model, d, eye, u, GEOM_GROUPS, 1, -1, hit)
        blocked = int(prim.model.geom_bodyid[hit[0]]) in set(h.body_ids.tolist())
        if blocked:
            break
    assert blocked, "the arm could not be put into the line of sight"
    assert "seen" in {det.object_id for det in prim.detect()}


@pytest.mark.parametrize("robot", ROBOTS)
def test_surface_filter(robot: str) -> None:
    prim = _prims(robot)
    assert [d.object_id for d in prim.detect("table")] == ["seen"]
    assert prim.detect("no_such_surface") == ()


def test_noise_is_seeded() -> None:
    a = _prims("pr2", seed=3).detect()
    b = _prims("pr2", seed=3).detect()
    c = _prims("pr2", seed=4).detect()
    assert a == b
    assert a[0].pose != c[0].pose


def test_little_helper_sees_what_its_platform_carries() -> None:
    world = table_world("little_helper")
    platform = get_profile("little_helper").skill.model.platform
    assert platform is not None
    world.add_surface(
        Surface(
            "deck", "platform", "platform", platform.size, 0.0, platform.origin, carried_by="r1"
        )
    )
    on_deck = OnSurface("deck", Pose((0.3, 0.35, BOX[2] / 2)))
    world.add_object(WorldObject("carried", "carried", "box", BOX, 0.3, on_deck))
    prim = SimPrimitives(build_scene(world), "r1")
    seen = {d.object_id: d.surface for d in prim.detect()}
    assert seen.get("carried") == "deck"
    assert [d.object_id for d in prim.detect("deck")] == ["carried"]
