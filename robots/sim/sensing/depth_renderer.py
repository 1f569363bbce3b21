"""Rendering depth and segmentation images of a scene's cameras (and its keyframes' pictures),
in one thread of its own.

Skills run in the thread of whoever runs them (robots at once: the dispatcher's, each skill a
greenlet, :mod:`robots.sim.world.lockstep`; the console runs each run in a thread of its own) and
an OpenGL context belongs to the thread that made it, so the images are drawn by one long-lived
thread per scene: it owns one OpenGL context, made on first use, whose offscreen buffer is the
largest image asked for so far; an image of another size is drawn in a viewport of it (a
context per image size cost 20-30 MB each with Mesa's llvmpipe). It keeps an ``MjData`` of its
own into which it puts the joint positions it is handed (forward kinematics only): rendering
never touches the simulation. Images are drawn only when perception asks for them. Quality: no
shadows, no multisampling (a blended edge pixel would carry a label that is neither object's).

Keyframes are drawn in the same context (a second context for them cost about 45 MB): lit, with
shadows from the context's shadow map, and supersampled in place of multisampling (drawn at k
times the size and averaged in k x k blocks, k x k the samples a pixel asked for).
"""

from __future__ import annotations

import weakref
from collections import deque
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.sensing.render import check_size, context_fields, select_backend
from robots.sim.sensing.worker import pose_state
from robots.sim.world.offscreen import Quality

Raw = tuple[NDArray[np.float32], NDArray[np.int32]]  # depth (h, w) [m], geom id (h, w) or -1
SCENE_MARGIN = 64  # scene geoms beyond the model's geoms and sites (tendons, decor)


class _Context:
    """One OpenGL context with an offscreen buffer of ``width`` x ``height`` (no multisampling)
    and a shadow map of ``shadowsize`` [px] (0: none), a scene drawn with segmentation colours
    (MuJoCo draws depth passes so, for depth precision: one pass gives the depth and every
    pixel's segment id + 1) and one drawn lit (pictures)."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int, shadowsize: int) -> None:
        select_backend()
        from mujoco.rendering.classic import gl_context

        self.size, self.shadowsize = (width, height), shadowsize
        with context_fields(model, (width, height), shadowsize, 0):
            self.gl = gl_context.GLContext(width, height)
            self.gl.make_current()
            self.con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.con)
        self.con.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self.scene = mujoco.MjvScene(model, maxgeom=model.ngeom + model.nsite + SCENE_MARGIN)
        flags = self.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        self.lit = mujoco.MjvScene(model, maxgeom=model.ngeom + model.nsite + SCENE_MARGIN)
        self.option = mujoco.MjvOption()
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        ext = model.stat.extent  # the clip planes, as mujoco.Renderer reads them
        self.clip = (float(model.vis.map.znear * ext), float(model.vis.map.zfar * ext))

    def draw(self, model: mujoco.MjModel, data: mujoco.MjData, cam: int, w: int, h: int) -> Raw:
        """Depth [m] (along the optical axis) and geom labels (h, w) of camera ``cam``."""
        self.gl.make_current()
        self.camera.fixedcamid = cam
        mujoco.mjv_updateScene(
            model, data, self.option, None, self.camera, mujoco.mjtCatBit.mjCAT_ALL, self.scene
        )
        rect = mujoco.MjrRect(0, 0, w, h)
        mujoco.mjr_render(rect, self.scene, self.con)
        rgb = np.empty((h, w, 3), dtype=np.uint8)
        z = np.empty((h, w), dtype=np.float32)
        mujoco.mjr_readPixels(rgb, z, rect, self.con)
        return np.flipud(self._metric(z)), np.flipud(self._labels(rgb))

    def picture(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        camera: mujoco.MjvCamera,
        w: int,
        h: int,
        shadows: bool,
    ) -> NDArray[np.uint8]:
        """An RGB image (h, w, 3) seen by ``camera``, lit as mujoco.Renderer draws it."""
        self.gl.make_current()
        self.lit.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows and self.shadowsize > 0
        mujoco.mjv_updateScene(
            model, data, self.option, None, camera, mujoco.mjtCatBit.mjCAT_ALL, self.lit
        )
        rect = mujoco.MjrRect(0, 0, w, h)
        mujoco.mjr_render(rect, self.lit, self.con)
        rgb = np.empty((h, w, 3), dtype=np.uint8)
        mujoco.mjr_readPixels(rgb, None, rect, self.con)
        return np.flipud(rgb)

    def _metric(self, z: NDArray[np.float32]) -> NDArray[np.float32]:
        """Distance along the optical axis [m] of a reversed-z depth buffer (mujoco.Renderer's
        conversion for perspective cameras, in float64)."""
        near, far = np.float32(self.clip[0]), np.float32(self.clip[1])
        c = np.float32(-0.5) * (-(far + near) / (far - near)) - np.float32(0.5)
        d = np.float32(-0.5) * (-(np.float32(2) * far * near) / (far - near))
        return (float(d) / (z.astype(np.float64) + float(c))).astype(np.float32)

    def _labels(self, rgb: NDArray[np.uint8]) -> NDArray[np.int32]:
        """Each pixel's geom id (-1: none) from its segmentation colour (segment id + 1)."""
        seg = rgb[..., 0].astype(np.int32)
        seg |= rgb[..., 1].astype(np.int32) << 8
        seg |= rgb[..., 2].astype(np.int32) << 16
        scene = self.scene
        lut = np.full(scene.ngeom + 1, -1, dtype=np.int32)
        geom = int(mujoco.mjtObj.mjOBJ_GEOM)
        for g in scene.geoms[: scene.ngeom]:
            if int(g.segid) >= 0 and int(g.objtype) == geom:
                lut[int(g.segid) + 1] = int(g.objid)
        return lut[np.clip(seg, 0, scene.ngeom)]

    def free(self) -> None:
        self.gl.make_current()
        self.con.free()
        self.gl.free()


class DepthRenderer:
    """Draws true depth and geom-label images (h, w) of ``model``'s cameras, and pictures, for
    given joint positions, in its own thread."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self._context: _Context | None = None
        self._least = (1, 1, 0)  # buffer width, height, shadow map side [px] to make it with
        self._closed = False
        self._data = mujoco.MjData(model)
        self._thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="depth")
        self.drawn = 0  # images drawn (depth and labels of one camera count one)
        self.pictures = 0  # pictures drawn

    def reserve(self, width: int, height: int, quality: Quality) -> None:
        """Make the context large enough for pictures of ``width`` x ``height`` at ``quality``
        when it is made (a caller that will ask for them says so first: a context remade larger
        costs more memory than one made large enough)."""
        k = supersampling(quality)
        self._thread.submit(self._reserve, width * k, height * k, _shadowsize(quality))

    def _reserve(self, width: int, height: int, shadowsize: int) -> None:
        w, h, s = self._least
        self._least = (max(w, width), max(h, height), max(s, shadowsize))

    def picture(
        self,
        qpos: NDArray[np.float64],
        camera: mujoco.MjvCamera,
        width: int,
        height: int,
        quality: Quality,
    ) -> NDArray[np.uint8]:
        """An RGB image (height, width, 3) of joint positions ``qpos`` (nq,) (copied) seen by
        ``camera``: with shadows if ``quality`` has them, supersampled for its samples."""
        check_size(width, height)
        k = supersampling(quality)
        check_size(width * k, height * k)
        job = self._thread.submit(
            self._picture, np.array(qpos, dtype=float), camera, width, height, quality
        )
        return job.result()

    def _picture(
        self,
        qpos: NDArray[np.float64],
        camera: mujoco.MjvCamera,
        width: int,
        height: int,
        quality: Quality,
    ) -> NDArray[np.uint8]:
        if self._closed:
            raise RuntimeError("the depth renderer is closed")
        k = supersampling(quality)
        ctx = self._context_for(width * k, height * k, _shadowsize(quality))
        pose_state(self.model, self._data, qpos)
        big = ctx.picture(self.model, self._data, camera, width * k, height * k, quality.shadows)
        self.pictures += 1
        return downsample(big, k)

    def render(
        self, qpos: NDArray[np.float64], cameras: Sequence[int], width: int, height: int
    ) -> list[Raw]:
        """Depth [m] (distance along the optical axis) and geom labels of each camera for joint
        positions ``qpos`` (nq,) (copied)."""
        check_size(width, height)
        job = self._thread.submit(
            self._draw, np.array(qpos, dtype=float), list(cameras), width, height
        )
        return job.result()

    def _draw(
        self, qpos: NDArray[np.float64], cameras: list[int], width: int, height: int
    ) -> list[Raw]:
        if self._closed:
            raise RuntimeError("the depth renderer is closed")
        ctx = self._context_for(width, height, 0)
        pose_state(self.model, self._data, qpos)
        out = []
        for cam in cameras:
            out.append(ctx.draw(self.model, self._data, cam, width, height))
            self.drawn += 1
        return out

    def _context_for(self, width: int, height: int, shadowsize: int) -> _Context:
        """The context, remade larger when this image does not fit its buffer or needs a larger
        shadow map than it has; made at least as large as reserved."""
        ctx = self._context
        if ctx is not None:
            if width <= ctx.size[0] and height <= ctx.size[1] and shadowsize <= ctx.shadowsize:
                return ctx
            ctx.free()
        self._reserve(width, height, shadowsize)  # the least grows: never smaller than before
        self._context = _Context(self.model, *self._least)
        return self._context

    def close(self, wait: bool = True) -> None:
        """Free the context (in its thread) and stop the thread; ``wait=False`` (from a
        finalizer, which may run in any thread, this one's own too): queue both, wait for
        neither."""
        self._closed = True
        try:
            job = self._thread.submit(self._free)
            if wait:
                job.result()
        except RuntimeError:  # at interpreter exit the thread is gone; so is the context
            pass
        self._thread.shutdown(wait=wait)

    def _free(self) -> None:
        ctx, self._context = self._context, None
        if ctx is not None:
            ctx.free()


def supersampling(quality: Quality) -> int:
    """k: a picture at ``quality`` is drawn at k times its size (k x k samples a pixel, about
    ``quality.samples``: 4 -> 2)."""
    return max(1, round(quality.samples**0.5))


def _shadowsize(quality: Quality) -> int:
    return quality.shadowsize if quality.shadows else 0


def downsample(image: NDArray[np.uint8], k: int) -> NDArray[np.uint8]:
    """The mean (rounded) of each k x k block of ``image`` (k h, k w, c): (h, w, c)."""
    if k == 1:
        return image
    total = np.full(image[::k, ::k].shape, k * k // 2, dtype=np.uint16)  # k <= 16
    for i in range(k):
        for j in range(k):
            total += image[i::k, j::k]
    return (total // (k * k)).astype(np.uint8)


_BY_SCENE: dict[int, tuple[weakref.ref[object], DepthRenderer]] = {}
_FREED: deque[DepthRenderer] = deque()  # renderers of freed scenes, closed at the next request


def depth_renderer(scene: object, model: mujoco.MjModel) -> DepthRenderer:
    """The scene's depth renderer (one per scene; closed after the scene is freed, at the next
    request for one). Keyed by the scene's id, checked against the scene itself: a new scene
    may get a freed one's id before that one's finalizer ran."""
    close_freed()
    key = id(scene)
    held = _BY_SCENE.get(key)
    if held is None or held[0]() is not scene:
        renderer = DepthRenderer(model)
        _BY_SCENE[key] = (weakref.ref(scene), renderer)
        weakref.finalize(scene, _FREED.append, renderer)
        return renderer
    return held[1]


def close_freed() -> None:
    """Close the renderers of the scenes freed since the last call, and forget them.

    Not done in the scene's finalizer: the garbage collector runs finalizers wherever an
    allocation triggers it, inside ``ThreadPoolExecutor.submit`` too, which holds the module's
    one shutdown lock that closing (``submit``, ``shutdown``) takes again: a deadlock. The
    finalizer only queues the renderer (a deque append takes no lock)."""
    while _FREED:
        try:
            renderer = _FREED.popleft()
        except IndexError:  # another thread took the last one
            return
        for key, (_, held) in list(_BY_SCENE.items()):
            if held is renderer:
                del _BY_SCENE[key]
        renderer.close()
