"""Offscreen rendering: a PNG of both robots that is not blank; renderers sized and reused."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from worlds import two_robot_world

from domain.errors import BadInputError
from robots.sim.sensing.render import make_renderer, render, render_png, renderers
from robots.sim.world.offscreen import BEFORE, LEAN
from robots.sim.world.scene import build_scene

pytestmark = pytest.mark.sim


def test_png_of_both_robots_is_not_blank(tmp_path: Path) -> None:
    scene = build_scene(two_robot_world())
    path = render_png(scene, tmp_path / "both.png", width=640, height=360)
    img = iio.imread(path)
    assert img.shape == (360, 640, 3)
    assert img.std() > 10.0  # not a flat colour
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 500


def test_robot_camera_sees_the_table() -> None:
    scene = build_scene(two_robot_world())
    img = render(scene, camera="pr2", width=320, height=240)
    table = np.array([0.62, 0.45, 0.3]) * 255
    brownish = np.linalg.norm(img.astype(float) - table, axis=2) < 80
    assert brownish.mean() > 0.3  # the PR2's head camera looks at table A


def test_unknown_camera_is_bad_input() -> None:
    scene = build_scene(two_robot_world())
    with pytest.raises(BadInputError, match="Cameras"):
        render(scene, camera="nope", width=64, height=48)


def test_render_command_writes_the_rotor_press_scene(tmp_path: Path) -> None:
    import argparse

    from planner.cli import render as cmd_render

    parser = argparse.ArgumentParser()
    cmd_render.add_parser(parser.add_subparsers())
    out = tmp_path / "rotor_press_pr2.png"
    args = parser.parse_args(
        [
            "render",
            "rotor_press",
            "--robot",
            "pr2",
            "-o",
            str(out),
            "--width",
            "320",
            "--height",
            "180",
        ]
    )
    assert args.run(args) == 0
    assert iio.imread(out).shape == (180, 320, 3)


def test_buffer_follows_the_requested_size() -> None:
    scene = build_scene(two_robot_world())
    before = scene.model.vis.global_.offwidth, scene.model.vis.global_.offheight
    renderer = make_renderer(scene.model, 320, 176, LEAN)
    ctx = renderer._mjr_context  # the GL buffer MuJoCo allocated
    assert (ctx.offWidth, ctx.offHeight) == (320, 176)
    assert (scene.model.vis.global_.offwidth, scene.model.vis.global_.offheight) == before
    renderer.close()


def test_fixed_buffer_of_the_before_settings_bounds_the_size() -> None:
    scene = build_scene(two_robot_world())
    with pytest.raises(BadInputError, match="larger than the offscreen buffer"):
        make_renderer(scene.model, 4000, 100, BEFORE)


def test_one_renderer_per_size_is_reused() -> None:
    scene = build_scene(two_robot_world())
    render(scene, width=160, height=96)
    first = renderers(scene).get(160, 96)
    render(scene, camera="pr2", width=160, height=96)
    render(scene, width=96, height=64)
    assert renderers(scene).get(160, 96) is first
    assert len(renderers(scene)) == 2


def test_image_size_out_of_range_is_bad_input() -> None:
    scene = build_scene(two_robot_world())
    with pytest.raises(BadInputError, match="out of range"):
        render(scene, width=0, height=48)
