"""The sensors' renderer: one OpenGL context, every image size drawn in a viewport of its buffer,
the same images as mujoco's own renderer draws at each size."""

from __future__ import annotations

import dataclasses
import functools

import mujoco
import numpy as np
import pytest

from planner.execution.session import load_scenario_world
from robots.sim.sensing.depth_renderer import DepthRenderer
from robots.sim.sensing.render import make_renderer, overview_camera
from robots.sim.world import offscreen
from robots.sim.world.offscreen import Quality
from robots.sim.world.scene import Scene, build_scene

RAW = Quality(shadows=False, shadowsize=1024, samples=0)


@functools.cache
def _scene() -> Scene:
    return build_scene(load_scenario_world("rotor_press"), seed=0)


def _mujoco_images(scene: Scene, cam: int, w: int, h: int) -> tuple[np.ndarray, np.ndarray]:
    """Depth and geom labels of mujoco.Renderer at its own size (a context of that size)."""
    r = make_renderer(scene.model, w, h, dataclasses.replace(offscreen.LEAN, worker=False), RAW)
    try:
        r.enable_depth_rendering()
        r.update_scene(scene.data, camera=cam)
        depth = r.render()
        r.enable_segmentation_rendering()
        r.update_scene(scene.data, camera=cam)
        seg = r.render()
    finally:
        r.close()
    return depth, np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)


@pytest.mark.parametrize("sizes", [[(640, 480), (320, 240)], [(320, 240), (640, 480)]])
def test_every_size_is_the_image_mujocos_renderer_draws_at_that_size(sizes: list) -> None:
    scene = _scene()
    renderer = DepthRenderer(scene.model)
    try:
        for w, h in sizes:  # the second size in the first's buffer, or the buffer made larger
            for cam in range(scene.model.ncam):
                depth, labels = renderer.render(scene.data.qpos, [cam], w, h)[0]
                want_depth, want_labels = _mujoco_images(scene, cam, w, h)
                assert depth.shape == (h, w)
                assert np.array_equal(depth, want_depth)
                assert np.array_equal(labels, want_labels)
    finally:
        renderer.close()


def _mujoco_picture(scene: Scene, cam: mujoco.MjvCamera, w: int, h: int) -> np.ndarray:
    """mujoco.Renderer's lit picture at twice the size with a 2048 px shadow map, averaged in
    2 x 2 blocks (rounded)."""
    q = Quality(shadows=True, shadowsize=2048, samples=0)
    r = make_renderer(
        scene.model, 2 * w, 2 * h, dataclasses.replace(offscreen.LEAN, worker=False), q
    )
    try:
        r.update_scene(scene.data, camera=cam)
        big = r.render().astype(np.uint16)
    finally:
        r.close()
    blocks = big[0::2, 0::2] + big[1::2, 0::2] + big[0::2, 1::2] + big[1::2, 1::2]
    return ((blocks + 2) // 4).astype(np.uint8)


def test_pictures_and_depth_images_share_the_context_each_as_mujoco_draws_it() -> None:
    scene = _scene()
    renderer = DepthRenderer(scene.model)
    still = Quality(shadows=True, shadowsize=2048, samples=4)  # supersampled 2 x 2
    cam = overview_camera(scene, 160, 120)
    try:
        depth_before = renderer.render(scene.data.qpos, [0], 320, 240)[0][0]
        picture = renderer.picture(scene.data.qpos, cam, 160, 120, still)  # remade with shadows
        depth_after, labels = renderer.render(scene.data.qpos, [0], 320, 240)[0]
        assert renderer.pictures == 1
        assert picture.shape == (120, 160, 3)
        assert np.array_equal(picture, _mujoco_picture(scene, cam, 160, 120))
        assert np.array_equal(depth_after, depth_before)
        assert np.array_equal(labels, _mujoco_images(scene, 0, 320, 240)[1])
    finally:
        renderer.close()
