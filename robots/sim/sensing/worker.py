"""A render thread: draws joint states of a scene while the physics runs on.

The physics thread hands over a copy of ``qpos`` and a camera; the thread puts the state into
an ``MjData`` of its own (forward kinematics only), draws it with its own renderer and passes
the image to a sink (the video writer, a PNG file). MuJoCo releases the GIL while it draws and
reads pixels, so on a machine with two cores drawing overlaps with stepping. The simulated
state is never touched: rendering cannot change the physics.

Frames are drawn in the order they were submitted; at most ``depth`` wait, after which
:meth:`RenderWorker.submit` blocks (memory stays bounded when drawing is slower than physics).
A waiting frame is its joint positions and camera (under a kilobyte), so the default lets the
render thread, which runs at a lower priority, fall a minute of simulated time behind (at ten
frames a second, half a megabyte) before the physics waits for it: on a busy machine the render
thread gets less of a core than the physics, and with 32 the physics of the factory_small video
run waited for it (with 4, 2-3 s); what is left at the end is drawn by :meth:`close`.
"""

from __future__ import annotations

import logging
import os
import queue
import threading
from collections.abc import Callable

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.sensing.render import RenderError, Renderers
from robots.sim.world.offscreen import Quality, RenderSettings

log = logging.getLogger(__name__)

Sink = Callable[[NDArray[np.uint8]], None]
_Job = tuple[NDArray[np.float64], mujoco.MjvCamera, Quality | None, Sink]


def pose_state(model: mujoco.MjModel, data: mujoco.MjData, qpos: NDArray[np.float64]) -> None:
    """Set ``data`` to joint positions ``qpos`` (nq,) with everything a frame shows computed:
    bodies, geoms, sites, cameras, lights and tendon paths."""
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_camlight(model, data)
    mujoco.mj_tendon(model, data)


NICE = 5  # the render thread's (and its GL threads') niceness above the physics thread's


def _yield_cpu() -> None:
    """Lower this thread's priority (Linux: niceness is per thread, and the rasterizer threads
    llvmpipe starts from it inherit it): when the cores are busy, physics and motion planning
    (which plans within a wall-clock budget) go first and frames wait in the queue."""
    try:
        tid = threading.get_native_id()
        os.setpriority(os.PRIO_PROCESS, tid, os.getpriority(os.PRIO_PROCESS, tid) + NICE)
    except (AttributeError, OSError):  # not Linux, or not permitted: same priority
        pass


class RenderWorker:
    """Draws ``width`` x ``height`` frames of ``model`` in a thread; :meth:`close` waits for
    the frames still queued and re-raises the first error the thread met (RenderError when no
    OpenGL context could be made: nothing is drawn after it)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        width: int,
        height: int,
        settings: RenderSettings | None = None,
        depth: int = 600,
    ) -> None:
        self.model, self.size, self.settings = model, (width, height), settings
        self.error: BaseException | None = None
        self.drawn = 0
        self._jobs: queue.Queue[_Job | None] = queue.Queue(maxsize=max(1, depth))
        self._thread = threading.Thread(target=self._loop, name="render", daemon=True)
        self._thread.start()

    def submit(
        self,
        qpos: NDArray[np.float64],
        camera: mujoco.MjvCamera,
        sink: Sink,
        quality: Quality | None = None,
    ) -> None:
        """Queue a frame of joint positions ``qpos`` (copied) seen by ``camera`` at ``quality``
        (default: the settings' ``still``) for ``sink``."""
        if self.error is not None:
            raise self.error
        self._jobs.put((np.array(qpos, dtype=np.float64), camera, quality, sink))

    def _loop(self) -> None:
        _yield_cpu()
        pool = Renderers(self.model, self.settings)
        data = mujoco.MjData(self.model)
        try:
            while (job := self._jobs.get()) is not None:
                if self.error is None:
                    self._draw(pool, data, job)
        finally:
            pool.close()

    def _draw(self, pool: Renderers, data: mujoco.MjData, job: _Job) -> None:
        qpos, camera, quality, sink = job
        try:
            renderer = pool.get(*self.size, quality)
            pose_state(self.model, data, qpos)
            renderer.update_scene(data, camera=camera)
            sink(np.asarray(renderer.render(), dtype=np.uint8))
            self.drawn += 1
        except Exception as e:  # kept and re-raised in the physics thread
            if not isinstance(e, RenderError):
                log.exception("render thread failed")
            self.error = e

    def close(self) -> None:
        """Draw what is queued, stop the thread, free its renderer; raise its error if any."""
        if self._thread.is_alive():
            self._jobs.put(None)
            self._thread.join()
        if self.error is not None:
            raise self.error
