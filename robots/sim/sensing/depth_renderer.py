"""Rendering depth and segmentation images of a scene's cameras, in one thread of its own.

Skills run in threads of their own (one per skill call, :mod:`robots.sim.world.lockstep`) and an
OpenGL context belongs to the thread that made it, so the images are drawn by one long-lived
thread per scene: it owns one ``mujoco.Renderer`` per image size, made on first use and reused,
and an ``MjData`` of its own into which it puts the joint positions it is handed (forward
kinematics only): rendering never touches the simulation. Images are drawn only when perception
asks for them. Quality: no shadows, no multisampling (a blended edge pixel would carry a label
that is neither object's).
"""

from __future__ import annotations

import dataclasses
import weakref
from collections import deque
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.sensing.render import Renderers
from robots.sim.sensing.worker import pose_state
from robots.sim.world import offscreen
from robots.sim.world.offscreen import Quality

RAW = Quality(shadows=False, shadowsize=1024, samples=0)
# the sensors' own render settings, whatever SKILLPLAN_RENDER says of pictures (off: no keyframes
# or video, and the robots still see): buffers fitted to the image, raw quality
SENSORS = dataclasses.replace(offscreen.LEAN, still=RAW, video=RAW, worker=False)
Raw = tuple[NDArray[np.float64], NDArray[np.int32]]  # depth (h, w) [m], geom id (h, w) or -1


class DepthRenderer:
    """Draws true depth and geom-label images (h, w) of ``model``'s cameras for given joint
    positions, in its own thread."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self._pool: Renderers | None = Renderers(model, SENSORS)
        self._data = mujoco.MjData(model)
        self._thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="depth")
        self.drawn = 0  # images drawn (depth and labels of one camera count one)

    def render(
        self, qpos: NDArray[np.float64], cameras: Sequence[int], width: int, height: int
    ) -> list[Raw]:
        """Depth [m] (distance along the optical axis) and geom labels of each camera for joint
        positions ``qpos`` (nq,) (copied)."""
        job = self._thread.submit(
            self._draw, np.array(qpos, dtype=float), list(cameras), width, height
        )
        return job.result()

    def _draw(
        self, qpos: NDArray[np.float64], cameras: list[int], width: int, height: int
    ) -> list[Raw]:
        if self._pool is None:
            raise RuntimeError("the depth renderer is closed")
        pose_state(self.model, self._data, qpos)
        r = self._pool.get(width, height, RAW)
        out = []
        for cam in cameras:
            r.enable_depth_rendering()
            r.update_scene(self._data, camera=cam)
            depth = np.asarray(r.render(), dtype=np.float64)
            r.disable_depth_rendering()
            out.append((depth, _labels_of_last_pass(r)))
            self.drawn += 1
        return out

    def close(self, wait: bool = True) -> None:
        """Free the renderers (in their thread) and stop the thread; ``wait=False`` (from a
        finalizer, which may run in any thread, this one's own too): queue both, wait for
        neither."""
        pool, self._pool = self._pool, None
        try:
            if pool is not None:
                job = self._thread.submit(pool.close)
                if wait:
                    job.result()
        except RuntimeError:  # at interpreter exit the thread is gone; so is the context
            pass
        self._thread.shutdown(wait=wait)


def _labels_of_last_pass(r: mujoco.Renderer) -> NDArray[np.int32]:
    """The geom labels (h, w) (-1: none) of the pass just drawn: a depth pass is drawn with
    segmentation colours (mujoco's Renderer does so for depth precision), so the colour buffer
    holds every pixel's segment id + 1 (read here, in the render's own context: one pass
    gives both images)."""
    rgb = np.empty((r.height, r.width, 3), dtype=np.uint8)
    mujoco.mjr_readPixels(rgb, None, r._rect, r._mjr_context)  # private: no public way
    img = rgb.astype(np.int32)
    seg = np.flipud(img[..., 0] + img[..., 1] * 256 + img[..., 2] * 65536)
    scene = r.scene
    lut = np.full(scene.ngeom + 1, -1, dtype=np.int32)
    geom = int(mujoco.mjtObj.mjOBJ_GEOM)
    for g in scene.geoms[: scene.ngeom]:
        if int(g.segid) >= 0 and int(g.objtype) == geom:
            lut[int(g.segid) + 1] = int(g.objid)
    return lut[np.clip(seg, 0, scene.ngeom)]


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
