"""Recording what the robot did: an MP4 (imageio + ffmpeg) sampled in simulated time, and keyframe
PNGs at the end of each skill, from a camera that follows the acting robot."""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from robots.sim.sensing.render import RenderError, overview_camera, select_backend
from robots.sim.world.scene import Scene

log = logging.getLogger(__name__)

FPS = 10  # video frames per simulated second
SIZE = (480, 360)  # width, height [px]


class Recorder:
    """Frames of ``scene`` into ``video`` (MP4) and PNG keyframes into ``keyframes``; either may
    be None. Call :meth:`on_step` after physics steps, :meth:`keyframe` at skill ends."""

    def __init__(self, scene: Scene, video: Path | None, keyframes: Path | None) -> None:
        self.scene, self.video, self.keyframes = scene, video, keyframes
        self.focus: str | None = None  # the robot the camera follows
        self._next = 0.0
        self._renderer: mujoco.Renderer | None = None
        self._writer: Any = None
        self.frames = 0

    @property
    def active(self) -> bool:
        return self.video is not None or self.keyframes is not None

    def _render(self) -> np.ndarray:
        if self._renderer is None:
            select_backend()
            self._renderer = mujoco.Renderer(self.scene.model, height=SIZE[1], width=SIZE[0])
        self._renderer.update_scene(self.scene.data, camera=self._camera())
        return np.asarray(self._renderer.render(), dtype=np.uint8)

    def _camera(self) -> mujoco.MjvCamera:
        cam = overview_camera(self.scene, *SIZE)
        if self.focus is not None:
            base = self.scene.base_pose(self.focus)
            cam.lookat[:] = [base.position[0], base.position[1], 0.7]
            cam.distance = 3.2
            cam.azimuth = math.degrees(base.yaw) - 135.0
            cam.elevation = -30.0
        return cam

    def on_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if self.video is None or data.time < self._next:
            return
        self._next = data.time + 1.0 / FPS
        if self._writer is None:
            import imageio.v2 as imageio

            self.video.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                self.video, fps=FPS, codec="libx264", quality=6, macro_block_size=8
            )
        self._writer.append_data(self._render())
        self.frames += 1

    def keyframe(self, name: str) -> Path | None:
        """A PNG of the scene now; without a working OpenGL it warns once and stops trying."""
        if self.keyframes is None:
            return None
        import imageio.v3 as iio

        try:
            image = self._render()
        except RenderError as e:
            log.warning("no keyframes for this run: %s", e)
            self.keyframes = None
            return None
        self.keyframes.mkdir(parents=True, exist_ok=True)
        path = self.keyframes / f"{name}.png"
        iio.imwrite(path, image)
        return path

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
            log.info("wrote %s (%d frames)", self.video, self.frames)
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
