"""Offscreen rendering of a scene: images and PNGs, renderers made to the size they draw.

The OpenGL backend is chosen before mujoco creates a context: ``MUJOCO_GL`` if set, else EGL
(headless; needs libegl1, libegl-mesa0, libgl1-mesa-dri, libgbm1, libopengl0), falling back to OSMesa
(needs libosmesa6) when EGL cannot make a context.
"""

from __future__ import annotations

import logging
import math
import os
import threading
import weakref
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # effective only if mujoco is not imported yet

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError, SkillplanError
from robots.sim.world import offscreen
from robots.sim.world.offscreen import Quality, RenderSettings
from robots.sim.world.scene import Scene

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


MAX_SIZE = 8192  # [px] the largest image side a renderer is made for
SCENE_MARGIN = 64  # scene geoms beyond the model's geoms and sites (tendons, decor)


def check_size(width: int, height: int) -> None:
    """Refuse an image size no offscreen buffer is made for."""
    if not (0 < width <= MAX_SIZE and 0 < height <= MAX_SIZE):
        raise BadInputError(
            f"image size {width}x{height} is out of range: each side from 1 to {MAX_SIZE} px"
        )


def make_renderer(
    model: mujoco.MjModel,
    width: int,
    height: int,
    settings: RenderSettings | None = None,
    quality: Quality | None = None,
) -> mujoco.Renderer:
    """A renderer of ``width`` x ``height`` images made with ``settings`` (default: the
    process's, :func:`robots.sim.world.offscreen.current`) at ``quality`` (default: the
    settings' ``still``).

    With ``settings.fit_buffer`` its offscreen buffer is exactly the image size; otherwise it is
    ``settings.buffer``. The model's visual fields are set while the renderer is made and then
    restored: the physics never sees them."""
    s = settings or offscreen.current()
    if not s.enabled:
        raise RenderError(f"offscreen rendering is off ({offscreen.ENV}=off)")
    check_size(width, height)
    buffer = (width, height) if s.fit_buffer else s.buffer
    if width > buffer[0] or height > buffer[1]:
        raise BadInputError(
            f"image size {width}x{height} is larger than the offscreen buffer"
            f" {buffer[0]}x{buffer[1]} of the {s.name!r} render settings"
        )
    q = quality or s.still
    select_backend()
    with context_fields(model, buffer, q.shadowsize, q.samples):
        renderer = mujoco.Renderer(
            model,
            height=height,
            width=width,
            max_geom=model.ngeom + model.nsite + SCENE_MARGIN,
            font_scale=mujoco.mjtFontScale.mjFONTSCALE_50,
        )
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = q.shadows
    return renderer


PLANE_GRID = 0.5  # [m] the side of the quads a plane is drawn with, at least

_MAKING = threading.Lock()  # one context made at a time: each restores what it found


@contextmanager
def context_fields(
    model: mujoco.MjModel, buffer: tuple[int, int], shadowsize: int, samples: int
) -> Iterator[None]:
    """The model's fields an OpenGL context is made from, set while it is made and then
    restored (MuJoCo reads them only then; the physics never reads them): the offscreen
    ``buffer`` (width, height) [px], the shadow map's side [px], the multisampling [samples a
    pixel], and planes drawn in quads of at least :data:`PLANE_GRID` a side.

    The scenes' floors are planes with a 5 cm rendering grid (MuJoCo's default), which is 32,000
    quads for a 10 x 8 m floor: with per-pixel lighting an image of them is the same to a few
    pixels as of a 0.5 m grid, and 40 % more work for Mesa's llvmpipe (a 480 x 360 video frame
    of factory_small's floor: 16 against 11 ms of CPU). A plane's third size is its rendering
    grid only."""
    glob, vq = model.vis.global_, model.vis.quality
    planes = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
    with _MAKING:
        saved = (glob.offwidth, glob.offheight, vq.shadowsize, vq.offsamples)
        grid = model.geom_size[planes, 2].copy()
        glob.offwidth, glob.offheight = buffer
        vq.shadowsize, vq.offsamples = shadowsize, samples
        model.geom_size[planes, 2] = np.maximum(grid, PLANE_GRID)
        try:
            yield
        finally:
            glob.offwidth, glob.offheight, vq.shadowsize, vq.offsamples = saved
            model.geom_size[planes, 2] = grid


class Renderers:
    """One renderer per image size (and quality) for ``model``, made on first use and then
    reused.

    A renderer's OpenGL context belongs to the thread that uses it: keep a pool per thread."""

    def __init__(self, model: mujoco.MjModel, settings: RenderSettings | None = None) -> None:
        self.model, self.settings = model, settings or offscreen.current()
        self._by_size: dict[tuple[int, int, Quality], mujoco.Renderer] = {}

    def get(self, width: int, height: int, quality: Quality | None = None) -> mujoco.Renderer:
        """The renderer of this size at ``quality`` (default: the settings' ``still``)."""
        q = quality or self.settings.still
        key = (width, height, q)
        if key not in self._by_size:
            self._by_size[key] = make_renderer(self.model, width, height, self.settings, q)
        return self._by_size[key]

    def __len__(self) -> int:
        return len(self._by_size)

    def close(self) -> None:
        for r in self._by_size.values():
            r.close()
        self._by_size.clear()


_POOLS: dict[int, Renderers] = {}  # by id(scene), dropped when the scene is


def renderers(scene: Scene) -> Renderers:
    """The main thread's renderer pool of ``scene`` (freed with the scene)."""
    key = id(scene)
    if key not in _POOLS:
        _POOLS[key] = Renderers(scene.model)
        weakref.finalize(scene, _POOLS.pop, key, None)
    return _POOLS[key]


def overview_camera(scene: Scene, width: int, height: int) -> mujoco.MjvCamera:
    """A free camera looking at the floor centre from the south-west, framing the whole floor."""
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
    cid = int(mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_CAMERA, camera))
    if cid < 0:
        names = [scene.model.camera(i).name for i in range(scene.model.ncam)]
        raise BadInputError(f"no camera {camera!r}. Cameras: {', '.join(names)}; or a robot id")
    return cid


def render(
    scene: Scene, camera: str | None = None, width: int = 1280, height: int = 720
) -> NDArray[np.uint8]:
    """An RGB image (height, width, 3) of the scene from ``camera`` (None: the overview)."""
    check_size(width, height)
    cam = overview_camera(scene, width, height) if camera is None else camera_id(scene, camera)
    renderer = renderers(scene).get(width, height)
    renderer.update_scene(scene.data, camera=cam)
    return np.asarray(renderer.render(), dtype=np.uint8)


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
