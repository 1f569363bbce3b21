"""Video and keyframes: frames drawn in the render thread or between steps, encoded as they
come, and the physics the same with or without them."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest
from worlds import two_robot_world

from domain.errors import BadInputError
from robots.sim.sensing.depth_renderer import depth_renderer
from robots.sim.sensing.render import make_renderer, overview_camera
from robots.sim.sensing.video import FPS, SIZE, Recorder
from robots.sim.sensing.worker import RenderWorker
from robots.sim.world import offscreen
from robots.sim.world.offscreen import LEAN
from robots.sim.world.scene import build_scene

pytestmark = pytest.mark.sim
INLINE = dataclasses.replace(LEAN, worker=False)  # drawn between physics steps


def _drive(scene, recorder: Recorder | None, steps: int) -> None:  # type: ignore[no-untyped-def]
    scene.data.ctrl[:] = 0.3  # every actuator moves: a run that is not standing still
    for _ in range(steps):
        scene.step()
        if recorder is not None:
            recorder.on_step(scene.model, scene.data)


@pytest.mark.parametrize("settings", [LEAN, INLINE], ids=["thread", "inline"])
def test_video_has_the_expected_frames_and_size(tmp_path: Path, settings) -> None:  # type: ignore[no-untyped-def]
    scene = build_scene(two_robot_world())
    video = tmp_path / "run.mp4"
    rec = Recorder(scene, video, tmp_path / "keyframes", settings)
    rec.focus = "pr2"
    _drive(scene, rec, 500)  # 1.0 s simulated
    key = rec.keyframe("01_pick")
    rec.close()
    assert rec.frames == FPS  # one frame per 1/FPS simulated seconds, the first at t = 0.002
    frames = iio.imread(video)
    assert frames.shape == (FPS, SIZE[1], SIZE[0], 3)
    assert key is not None and iio.imread(key).shape == (SIZE[1], SIZE[0], 3)


def test_thread_draws_the_pose_of_the_current_joints() -> None:
    # after mj_step the physics data holds the poses of the step's start; the thread draws qpos
    scene = build_scene(two_robot_world())
    _drive(scene, None, 200)
    now = mujoco.MjData(scene.model)
    mujoco.mj_copyData(now, scene.model, scene.data)
    mujoco.mj_forward(scene.model, now)  # a copy: the physics data is never recomputed
    cam = overview_camera(scene, 160, 96)
    renderer = make_renderer(scene.model, 160, 96, LEAN)
    renderer.update_scene(now, camera=cam)
    direct = renderer.render().copy()
    renderer.close()
    drawn: list[np.ndarray] = []
    worker = RenderWorker(scene.model, 160, 96, LEAN)
    worker.submit(scene.data.qpos, cam, drawn.append)
    worker.close()
    assert np.array_equal(drawn[0], direct)


def test_recording_leaves_the_physics_unchanged(tmp_path: Path) -> None:
    plain, filmed = build_scene(two_robot_world()), build_scene(two_robot_world())
    _drive(plain, None, 300)
    rec = Recorder(filmed, tmp_path / "v.mp4", tmp_path / "k", LEAN)
    _drive(filmed, rec, 150)
    rec.keyframe("mid")
    _drive(filmed, rec, 150)
    rec.close()
    assert np.array_equal(plain.data.qpos, filmed.data.qpos)
    assert np.array_equal(plain.data.qvel, filmed.data.qvel)


def test_rendering_off_refuses_a_video_and_skips_keyframes(tmp_path: Path) -> None:
    scene = build_scene(two_robot_world())
    with pytest.raises(BadInputError, match="--video needs offscreen rendering"):
        Recorder(scene, tmp_path / "v.mp4", None, offscreen.OFF)
    rec = Recorder(scene, None, tmp_path / "k", offscreen.OFF)
    assert not rec.active and rec.keyframe("x") is None
    rec.close()


def test_unknown_render_setting_names_the_valid_ones(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(offscreen.ENV, "fast")
    with pytest.raises(BadInputError, match="lean, before, off"):
        offscreen.current()


@pytest.mark.parametrize("shared", [True, False])
def test_keyframes_are_drawn_in_the_sensors_context_when_shared(
    tmp_path: Path, shared: bool
) -> None:
    scene = build_scene(two_robot_world())
    rec = Recorder(scene, None, tmp_path / "k", dataclasses.replace(LEAN, shared=shared))
    rec.focus = "pr2"
    key = rec.keyframe("01_pick")
    rec.close()
    assert key is not None and iio.imread(key).shape == (SIZE[1], SIZE[0], 3)
    assert depth_renderer(scene, scene.model).pictures == (1 if shared else 0)
