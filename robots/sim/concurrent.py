"""Several robots at once in the sim backend: the lockstep loop over one MuJoCo world.

:class:`SimClock` turns the backend's scene to lockstep (:mod:`robots.sim.world.lockstep`): the
dispatcher starts a robot's skill with :meth:`SimClock.start` and calls :meth:`SimClock.advance`,
which gives every active robot its turn, holds the idle robots' bases, steps the physics once,
records the video frame and watches for robot-robot contact (any contact between the geoms of
two robots; :attr:`SimClock.touching` names the robots of this tick's contacts).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from robots.sim.backend import SimBackend
from robots.sim.world.lockstep import Lockstep


class SimClock:
    def __init__(self, backend: SimBackend) -> None:
        self.backend, self.scene = backend, backend.scene
        self.lock = Lockstep()
        self.scene.lockstep = self.lock
        owner = np.full(self.scene.model.ngeom, -1, dtype=int)
        self.names = sorted(self.scene.robots)
        for k, rid in enumerate(self.names):
            owner[np.asarray(self.scene.robot(rid).geom_ids, dtype=int)] = k
        self._owner = owner
        robot = owner >= 0  # (ngeom, ngeom): a pair of geoms of two different robots
        self._between = robot[:, None] & robot[None, :] & (owner[:, None] != owner[None, :])
        self.touching: set[str] = set()
        self.contacts = 0  # ticks with robot-robot contact

    def now(self) -> float:
        return self.scene.time

    def start(self, robot: str, fn: Callable[[], Any]) -> None:
        self.lock.start(robot, fn)

    @property
    def busy(self) -> tuple[str, ...]:
        return self.lock.robots

    def advance(self) -> list[tuple[str, Any, BaseException | None]]:
        """One tick: every active robot's turn, then one physics step; the skills that ended."""
        ended = self.lock.round()
        busy = set(self.lock.robots)
        for rid in self.names:
            if rid not in busy:
                self.backend.prims[rid].hold_base()
        mujoco.mj_step(self.scene.model, self.scene.data)
        self.backend.recorder.on_step(self.scene.model, self.scene.data)
        while self.backend.keyframes_due:
            self.backend.recorder.keyframe(self.backend.keyframes_due.pop(0))
        self._watch()
        return ended

    def _watch(self) -> None:
        d = self.scene.data
        self.touching = set()
        if d.ncon == 0:
            return
        geom = d.contact.geom[: d.ncon]  # (ncon, 2)
        hit = self._between[geom[:, 0], geom[:, 1]]
        if np.count_nonzero(hit):
            self.contacts += 1
            for k in np.unique(self._owner[geom[hit]]):
                self.touching.add(self.names[int(k)])

    def close(self) -> None:
        self.lock.close()
        self.scene.lockstep = None
