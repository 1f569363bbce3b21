"""Offscreen rendering of a scene to PNG.

The OpenGL backend is chosen before mujoco creates a context: ``MUJOCO_GL`` if set, else EGL
(headless; needs libegl1, libegl-mesa0, libgl1-mesa-dri, libgbm1, libopengl0), falling back to OSMesa
(needs libosmesa6) when EGL cannot make a context.
"""

from __future__ import annotations

import logging
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

os.environ.setdefault("MUJOCO_GL", "egl")  # effective only if mujoco is not imported yet

import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError, SkillplanError
from robots.sim.world.scene import Scene

if TYPE_CHECKING:
    import mujoco  # untyped: these annotations are Any for mypy

log = logging.getLogger(__name__)

_BACKENDS = ("egl", "osmesa")


class RenderError(SkillplanError):
    """No OpenGL backend could render (install the packages named in the message)."""


def _probe(backend: str) -> type:
    """The GLContext class of ``backend`` after making (and freeing) a 1x1 context with it."""
    if backend == "egl":
        from mujoco.egl import GLContext
    else:
        from mujoco.osmesa import GLContext
    ctx = GLContext(1, 1)
    ctx.free()
    return GLContext


def select_backend() -> str:
    """Make mujoco's renderer use EGL, else OSMesa, unless MUJOCO_GL chose one at import.

    Raises RenderError naming the packages to install when neither works."""
    from mujoco.rendering.classic import gl_context

    chosen = str(getattr(gl_context, "_MUJOCO_GL", ""))
    if chosen in _BACKENDS:
        return chosen
    errors = []
    for backend in _BACKENDS:
        try:
            gl_context.GLContext = _probe(backend)
            os.environ["MUJOCO_GL"] = backend
            log.debug("offscreen rendering with %s", backend)
            return backend
        except Exception as exc:  # the GL stacks raise assorted types
            errors.append(f"{backend}: {exc}")
    raise RenderError(
        "no offscreen OpenGL backend works ("
        + "; ".join(errors)
        + "). Install EGL (apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1 libopengl0) or"
        " OSMesa (apt-get install -y libosmesa6), or set MUJOCO_GL"
    )


def _make_renderer(scene: Scene, width: int, height: int) -> mujoco.Renderer:
    import mujoco

    select_backend()
    return mujoco.Renderer(scene.model, height=height, width=width)


def overview_camera(scene: Scene, width: int, height: int) -> mujoco.MjvCamera:
    """A free camera looking at the floor centre from the south-west, framing the whole floor."""
    import mujoco

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    fx, fy = scene.world.floor
    cam.lookat[:] = [fx / 2, fy / 2, 0.4]
    cam.azimuth = 60.0  # looking towards +x +y
    cam.elevation = -38.0
    fovy = math.radians(float(scene.model.vis.global_.fovy))
    aspect = width / height
    half = 0.42 * math.hypot(fx, fy)
    cam.distance = half / math.tan(fovy / 2) / min(1.0, aspect)
    return cam


def camera_id(scene: Scene, camera: str) -> int:
    """A camera id by scene name (``little_helper/mast_camera``) or by ``<robot>`` (its main
    camera)."""
    if camera in scene.robots:
        return scene.robots[camera].camera
    import mujoco

    cid = int(mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_CAMERA, camera))
    if cid < 0:
        names = [scene.model.camera(i).name for i in range(scene.model.ncam)]
        raise BadInputError(f"no camera {camera!r}. Cameras: {', '.join(names)}; or a robot id")
    return cid


def render(
    scene: Scene, camera: str | None = None, width: int = 1280, height: int = 720
) -> NDArray[np.uint8]:
    """An RGB image (height, width, 3) of the scene from ``camera`` (None: the overview)."""
    vis = scene.model.vis.global_
    if not (0 < width <= vis.offwidth and 0 < height <= vis.offheight):
        raise BadInputError(
            f"image size {width}x{height} is out of range: at most {vis.offwidth}x{vis.offheight}"
        )
    renderer = _make_renderer(scene, width, height)
    try:
        cam = overview_camera(scene, width, height) if camera is None else camera_id(scene, camera)
        renderer.update_scene(scene.data, camera=cam)
        return np.asarray(renderer.render(), dtype=np.uint8)
    finally:
        renderer.close()


def render_png(
    scene: Scene,
    path: str | Path,
    camera: str | None = None,
    width: int = 1280,
    height: int = 720,
) -> Path:
    """Render the scene to a PNG file at ``path``; returns the path."""
    import imageio.v3 as iio

    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out, render(scene, camera, width, height))
    log.info("rendered %s (%dx%d)", out, width, height)
    return out


class Recorder:
    """Video frames of a scene: use as an ``on_step(model, data)`` hook, then ``write``.

    every: keep one frame per ``every`` physics steps (25 fps at the 0.002 s step with 20).
    camera: as for :func:`render` (None: the overview). Width and height should be multiples
    of 16 for H.264.
    """

    def __init__(
        self,
        scene: Scene,
        camera: str | None = None,
        width: int = 768,
        height: int = 432,
        every: int = 20,
    ) -> None:
        self.scene, self.every, self._n = scene, max(1, every), 0
        self.frames: list[NDArray[np.uint8]] = []
        self._renderer = _make_renderer(scene, width, height)
        self._camera = (
            overview_camera(scene, width, height) if camera is None else camera_id(scene, camera)
        )

    def __call__(self, model: object, data: object) -> None:
        self._n += 1
        if self._n % self.every == 0:
            self.capture()

    def capture(self) -> None:
        """Add a frame of the scene as it is now."""
        self._renderer.update_scene(self.scene.data, camera=self._camera)
        self.frames.append(np.asarray(self._renderer.render(), dtype=np.uint8).copy())

    def write(self, path: str | Path, fps: float | None = None) -> Path:
        """Write the frames as a video (.mp4 via ffmpeg, or .gif); returns the path."""
        import imageio.v3 as iio

        if not self.frames:
            raise BadInputError("no frames recorded: run the simulation with this hook first")
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        rate = fps or 1.0 / (self.every * float(self.scene.model.opt.timestep))
        iio.imwrite(out, np.stack(self.frames), fps=rate)
        log.info("wrote %d frames to %s", len(self.frames), out)
        return out

    def close(self) -> None:
        self._renderer.close()
