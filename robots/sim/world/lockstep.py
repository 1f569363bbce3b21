"""One physics clock for several robots running skills at once.

Skill code calls blocking primitives; each active robot runs its skill in a thread of its own,
but only one thread runs at any moment: the main loop gives every robot a turn in a fixed order
(sorted robot ids), a robot's turn lasts until its primitive reaches its next physics step
(:meth:`Lockstep.tick`: it has written its controls for the tick) or its skill ends, and once
every active robot has had its turn the main loop steps the physics once. No two threads ever run
together, so a run is deterministic for a seed (the order of turns is fixed, there are no races).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

MAIN = "<main>"


@dataclass
class _Worker:
    robot: str
    fn: Callable[[], Any]
    thread: threading.Thread | None = None
    done: bool = False
    result: Any = None
    error: BaseException | None = None
    stop: bool = field(default=False)


class Stopped(Exception):
    """Raised in a robot's thread when the run is torn down (internal)."""


class Lockstep:
    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._turn = MAIN
        self._workers: dict[str, _Worker] = {}

    @property
    def robots(self) -> tuple[str, ...]:
        """The robots running a skill now."""
        return tuple(sorted(self._workers))

    def start(self, robot: str, fn: Callable[[], Any]) -> None:
        """Run ``fn`` (a skill) for ``robot``, taking turns from the next round on."""
        if robot in self._workers:
            raise RuntimeError(f"{robot} already runs a skill")
        w = _Worker(robot, fn)
        w.thread = threading.Thread(
            target=self._body, args=(w,), name=f"robot-{robot}", daemon=True
        )
        self._workers[robot] = w
        w.thread.start()

    def owns(self, robot: str) -> bool:
        """Whether the calling thread is ``robot``'s skill thread."""
        w = self._workers.get(robot)
        return w is not None and threading.current_thread() is w.thread

    def tick(self, robot: str) -> None:
        """From ``robot``'s thread: its controls for this tick are set; wait for the next turn
        (after the physics has stepped)."""
        with self._cond:
            self._turn = MAIN
            self._cond.notify_all()
            self._cond.wait_for(lambda: self._turn == robot)
            if self._workers[robot].stop:
                raise Stopped(robot)

    def round(self) -> list[tuple[str, Any, BaseException | None]]:
        """Give every active robot one turn, in order; the robots whose skill ended in it, with
        what it returned or raised. The caller then steps the physics once."""
        ended = []
        for robot in sorted(self._workers):
            w = self._workers[robot]
            self._pass(robot)
            if w.done:
                ended.append((robot, w.result, w.error))
        for robot, _, _ in ended:
            w = self._workers.pop(robot)
            assert w.thread is not None
            w.thread.join()
        return ended

    def _pass(self, robot: str) -> None:
        with self._cond:
            self._turn = robot
            self._cond.notify_all()
            self._cond.wait_for(lambda: self._turn == MAIN)

    def _body(self, w: _Worker) -> None:
        with self._cond:
            self._cond.wait_for(lambda: self._turn == w.robot)
        try:
            w.result = w.fn()
        except BaseException as e:  # handed to the main thread
            w.error = e
        with self._cond:
            w.done = True
            self._turn = MAIN
            self._cond.notify_all()

    def close(self) -> None:
        """Stop every robot thread still waiting for a turn (their skills raise Stopped)."""
        for robot in list(self._workers):
            self._workers[robot].stop = True
            self._pass(robot)
            w = self._workers.pop(robot)
            assert w.thread is not None
            w.thread.join(timeout=5.0)
