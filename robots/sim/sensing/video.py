"""Recording what the robot did: an MP4 (imageio + ffmpeg) sampled in simulated time, and keyframe
PNGs at the end of each skill, from a camera that follows the acting robot."""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.sensing.depth_renderer import depth_renderer
from robots.sim.sensing.render import RenderError, Renderers, overview_camera
from robots.sim.sensing.worker import RenderWorker, Sink
from robots.sim.world import offscreen
from robots.sim.world.offscreen import Quality, RenderSettings
from robots.sim.world.scene import Scene

log = logging.getLogger(__name__)

FPS = 10  # video frames per simulated second
SIZE = (480, 360)  # width, height [px]


class Recorder:
    """Frames of ``scene`` into ``video`` (MP4) and PNG keyframes into ``keyframes``; either may
    be None. Call :meth:`on_step` after physics steps, :meth:`keyframe` at skill ends, and
    :meth:`close` at the end (it waits for the frames still being drawn).

    settings: how frames are drawn (default: the process's, ``SKILLPLAN_RENDER``). With
    ``settings.worker`` a render thread draws and encodes video frames while the physics runs
    on; otherwise they are drawn between physics steps. Video frames are encoded as they come;
    keyframes are drawn between skills, with ``settings.shared`` in the OpenGL context the
    scene's sensors draw in (one context for both)."""

    def __init__(
        self,
        scene: Scene,
        video: Path | None,
        keyframes: Path | None,
        settings: RenderSettings | None = None,
    ) -> None:
        self.settings = settings or offscreen.current()
        if not self.settings.enabled:
            if video is not None:
                offscreen.check_video(self.settings)
            keyframes = None
        self.scene, self.video, self.keyframes = scene, video, keyframes
        self.focus: str | None = None  # the robot the camera follows
        self._next = 0.0
        self._pool = Renderers(scene.model, self.settings)
        self._worker: RenderWorker | None = None
        self._writer: Any = None
        self.frames = 0
        if self.keyframes is not None and self.settings.shared:
            depth_renderer(scene, scene.model).reserve(*SIZE, self.settings.still)

    @property
    def active(self) -> bool:
        return self.video is not None or self.keyframes is not None

    def _draw(self, sink: Sink, quality: Quality, *, here: bool = False) -> None:
        """Draw the scene as it is now into ``sink``: in the render thread when the settings
        have one, else (or with ``here``) in this thread."""
        camera = self.camera()
        if self.settings.worker and not here:
            if self._worker is None:
                self._worker = RenderWorker(self.scene.model, *SIZE, self.settings)
            self._worker.submit(self.scene.data.qpos, camera, sink, quality)
            return
        renderer = self._pool.get(*SIZE, quality)
        renderer.update_scene(self.scene.data, camera=camera)
        sink(np.asarray(renderer.render(), dtype=np.uint8))

    def camera(self) -> mujoco.MjvCamera:
        """The overview, or behind ``focus`` (the acting robot) when it is set."""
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
            self._writer = open_writer(self.video, self.settings.preset)
        self._draw(self._writer.append_data, self.settings.video)
        self.frames += 1

    def keyframe(self, name: str) -> Path | None:
        """A PNG of the scene now; without a working OpenGL it warns once and stops trying.

        Drawn in this thread, between skills: a keyframe in the render thread would compete
        for the CPU with the motion planning that starts the next skill (OMPL plans within a
        wall-clock budget)."""
        if self.keyframes is None:
            return None
        self.keyframes.mkdir(parents=True, exist_ok=True)
        path = self.keyframes / f"{name}.png"
        try:
            if self.settings.shared:
                shared = depth_renderer(self.scene, self.scene.model)
                camera, q = self.camera(), self.settings.still
                write_png(path, shared.picture(self.scene.data.qpos, camera, *SIZE, q))
            else:
                self._draw(lambda image: write_png(path, image), self.settings.still, here=True)
        except RenderError as e:
            self._no_keyframes(e)
            return None
        return path

    def _no_keyframes(self, e: RenderError) -> None:
        log.warning("no keyframes for this run: %s", e)
        self.keyframes = None

    def close(self) -> None:
        """Finish drawing and encoding; a render error stops keyframes with a warning and is
        raised when a video was asked for."""
        worker, self._worker = self._worker, None
        try:
            if worker is not None:
                worker.close()
        except RenderError as e:
            if self.video is not None:
                raise
            self._no_keyframes(e)
        finally:
            if self._writer is not None:
                self._writer.close()
                self._writer = None
                log.info("wrote %s (%d frames)", self.video, self.frames)
            self._pool.close()


def open_writer(path: Path, preset: str = "medium") -> Any:
    """An H.264 MP4 writer at ``FPS`` with x264 ``preset``, fed one frame at a time (ffmpeg
    encodes them as they come)."""
    import imageio.v2 as imageio

    path.parent.mkdir(parents=True, exist_ok=True)
    return imageio.get_writer(
        path,
        fps=FPS,
        codec="libx264",
        quality=6,
        macro_block_size=8,
        ffmpeg_params=["-preset", preset],
    )


def write_png(path: Path, image: NDArray[np.uint8]) -> None:
    import imageio.v3 as iio

    iio.imwrite(path, image)
