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
from robots.sim.sensing.render import make_renderer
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
