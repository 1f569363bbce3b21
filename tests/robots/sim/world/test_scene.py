"""The scene builder: world -> MuJoCo, both robots, objects resting on tables."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scene_probes import gripper_width, set_arm_joints, wrist_force
from worlds import holding_world, two_robot_world

from domain.world.model import World
from robots.profiles import get_profile
from robots.sim.world.scene import build_scene


def test_both_robots_are_in_one_scene_with_prefixed_names(world: World) -> None:
    scene = build_scene(world)
    assert set(scene.robots) == {"pr2", "lh"}
    assert scene.model.actuator("pr2/gripper").id != scene.model.actuator("lh/gripper").id
    for rid, h in scene.robots.items():
        assert len(h.arm_qpos) == 7 and len(h.base_qpos) == 3
        assert scene.model.site(h.tool_site).name == h.name(h.profile.tool_site)
        assert set(h.arm_body_ids) <= set(h.body_ids)
        assert scene.base_pose(rid).distance(world.robots[rid].pose) < 1e-9


def test_robots_start_in_the_home_posture(world: World) -> None:
    scene = build_scene(world)
    for rid, h in scene.robots.items():
        assert np.allclose(scene.arm_joints(rid), h.profile.arm_posture("home"))


@pytest.mark.sim
def test_boxes_rest_on_tables_after_one_second(world: World) -> None:
    scene = build_scene(world)
    start = {oid: scene.object_pose(oid) for oid in world.objects}
    scene.step(round(1.0 / scene.model.opt.timestep))
    for oid, before in start.items():
        after = scene.object_pose(oid)
        assert after.distance(before) < 0.003, oid
        assert after.distance(world.object_pose(oid)) < 0.003, oid


def test_the_platform_is_on_the_deck(world: World) -> None:
    scene = build_scene(world)
    geom = scene.model.geom("lh/platform:lh_platform")
    top = scene.data.geom_xpos[geom.id][2] + geom.size[2]
    assert top == pytest.approx(0.55, abs=1e-6)


@pytest.mark.sim
def test_same_seed_same_scene_and_motion() -> None:
    a, b = build_scene(two_robot_world(), seed=3), build_scene(two_robot_world(), seed=3)
    assert np.array_equal(a.model.geom_friction, b.model.geom_friction)
    a.step(200)
    b.step(200)
    assert np.array_equal(a.data.qpos, b.data.qpos)
    c = build_scene(two_robot_world(), seed=4)
    assert not np.array_equal(a.model.geom_friction, c.model.geom_friction)


@pytest.mark.sim
@pytest.mark.parametrize("model", ["pr2", "little_helper"])
@pytest.mark.parametrize("mass", [0.2, 2.0])
def test_a_held_box_stays_in_the_gripper_by_friction(model: str, mass: float) -> None:
    scene = build_scene(holding_world(model, mass))
    before = scene.tool_pose("r").inverse() @ scene.object_pose("b")
    scene.step(1000)
    after = scene.tool_pose("r").inverse() @ scene.object_pose("b")
    assert after.distance(before) < 0.005
    assert gripper_width(scene, "r") == pytest.approx(0.07, abs=0.002)
    assert scene.model.neq == 1 and scene.model.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT  # no weld


@pytest.mark.sim
def test_wrist_sensor_feels_the_held_weight() -> None:
    light = build_scene(holding_world("little_helper", 0.2))
    heavy = build_scene(holding_world("little_helper", 2.0))
    for s in (light, heavy):
        s.step(500)
    diff = np.linalg.norm(wrist_force(heavy, "r")) - np.linalg.norm(wrist_force(light, "r"))
    assert diff == pytest.approx(1.8 * 9.81, rel=0.05)


@pytest.mark.sim
def test_arm_holds_a_commanded_posture(world: World) -> None:
    scene = build_scene(world)
    q = get_profile("little_helper").arm_posture("transport")
    set_arm_joints(scene, "lh", q)
    scene.step(500)
    assert np.max(np.abs(scene.arm_joints("lh") - np.array(q))) < 0.01


@pytest.mark.parametrize("model", ["pr2", "little_helper"])
def test_tool_frame_is_between_the_pads_z_along_fingers_y_closing(model: str) -> None:
    scene = build_scene(holding_world(model, 0.5))
    h = scene.robots["r"]
    m, d = scene.model, scene.data
    pads = [g for g in h.geom_ids if m.geom_condim[g] == 4]  # the two fingertip pads
    assert len(pads) == 2
    a, b = (d.geom_xpos[g] for g in pads)
    tool = scene.tool_pose("r")
    assert np.linalg.norm((a + b) / 2 - tool.t) < 1e-6
    closing = (a - b) / np.linalg.norm(a - b)
    assert abs(closing @ tool.rotation[:, 1]) == pytest.approx(1.0, abs=1e-6)
    palm = scene.body_pose(int(h.gripper_body_ids[0])).t
    assert (tool.t - palm) @ tool.rotation[:, 2] > 0.1  # +z points out of the palm


def test_an_object_whose_label_names_a_colour_is_drawn_in_it() -> None:
    """pr2_tabletop's "blue box" is blue and its "green box" green (the hue cycle drew them
    green and blue); a label without a colour word keeps the cycle's colour."""
    from planner.execution.session import open_session
    from robots.sim.world.mjcf_world import NAMED_COLOURS, colour_of

    world = open_session("pr2_tabletop").world
    scene = build_scene(world)
    for oid, colour in (("blue_box", "blue"), ("green_box", "green"), ("red_box", "red")):
        rgba = scene.model.geom(oid).rgba
        assert np.allclose(rgba[:3], NAMED_COLOURS[colour])
    assert colour_of("small box", 3) == colour_of("box", 3) != colour_of("box", 4)
