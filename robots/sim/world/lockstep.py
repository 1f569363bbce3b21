"""One physics clock for several robots running skills at once.

Skill code calls blocking primitives; each active robot runs its skill in a thread of its own,
but only one thread runs at any moment: the main loop gives every robot a turn in a fixed order
(sorted robot ids), a robot's turn lasts until its primitive reaches its next physics step
(:meth:`Lockstep.tick`: it has written its controls for the tick) or its skill ends, and once
every active robot has had its turn the main loop steps the physics once. No two threads ever run
together, so a run is deterministic for a seed (the order of turns is fixed, there are no races).

The turn is handed over as a baton: every thread waits on a lock of its own (held until its turn
comes) and the thread whose turn ends releases the next one's, so a hand-over wakes only the
thread whose turn it is (one shared condition woke every waiting thread at every hand-over,
each to take the GIL and go back to sleep: about half of a two-robot tick's cost, and more on a
busy machine, where each wake-up waits for a core).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


def _baton() -> threading.Lock:
    """A lock already held: its owner's turn starts when another thread releases it."""
    lock = threading.Lock()
    lock.acquire()
    return lock


@dataclass
class _Worker:
    robot: str
    fn: Callable[[], Any]
    thread: threading.Thread | None = None
    done: bool = False
    result: Any = None
    error: BaseException | None = None
    stop: bool = False
    turn: threading.Lock = field(default_factory=_baton)  # released: this robot's turn


class Stopped(Exception):
    """Raised in a robot's thread when the run is torn down (internal)."""


class Lockstep:
    def __init__(self) -> None:
        self._main = _baton()  # released: the main loop's turn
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
        w = self._workers[robot]
        self._main.release()
        w.turn.acquire()
        if w.stop:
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
        """``robot``'s turn; back here when it ticks or its skill ends."""
        self._workers[robot].turn.release()
        self._main.acquire()

    def _body(self, w: _Worker) -> None:
        w.turn.acquire()
        try:
            w.result = w.fn()
        except BaseException as e:  # handed to the main thread
            w.error = e
        w.done = True
        self._main.release()

    def close(self) -> None:
        """Stop every robot thread still waiting for a turn (their skills raise Stopped)."""
        for robot in list(self._workers):
            self._workers[robot].stop = True
            self._pass(robot)
            w = self._workers.pop(robot)
            assert w.thread is not None
            w.thread.join(timeout=5.0)
