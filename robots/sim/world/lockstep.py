"""One physics clock for several robots running skills at once.

Skill code calls blocking primitives; each active robot runs its skill in a greenlet of its own
(a coroutine with a stack of its own, in the thread of the main loop), and the main loop gives
every robot a turn in a fixed order (sorted robot ids): a robot's turn lasts until its primitive
reaches its next physics step (:meth:`Lockstep.tick`: it has written its controls for the tick)
or its skill ends, and once every active robot has had its turn the main loop steps the physics
once. One turn runs at any moment and a turn is handed over only at these points, so a run is
deterministic for a seed (the order of turns is fixed, there are no races).

Greenlets, not threads: handing a turn from one thread to another woke that thread through the
operating system and the GIL, four hand-overs a tick with two robots (33,000 ticks in
factory_small's two-goal run): 50-100 us a hand-over on a quiet machine, and on a busy one each
wait for a core (half the run's wall time at a load of 3 on two cores). A greenlet switch is a
microsecond and leaves the second core to the video's render thread.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import greenlet


@dataclass
class _Worker:
    robot: str
    fn: Callable[[], Any]
    glet: greenlet.greenlet | None = None
    done: bool = False
    result: Any = None
    error: BaseException | None = None
    stop: bool = False


class Stopped(Exception):
    """Raised in a robot's skill when the run is torn down (internal)."""


class Lockstep:
    """The turns of the robots' skills; made, started, ticked and closed in one thread."""

    def __init__(self) -> None:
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
        w.glet = greenlet.greenlet(lambda: self._body(w), parent=greenlet.getcurrent())
        self._workers[robot] = w

    def owns(self, robot: str) -> bool:
        """Whether the caller runs in ``robot``'s skill."""
        w = self._workers.get(robot)
        return w is not None and greenlet.getcurrent() is w.glet

    def tick(self, robot: str) -> None:
        """From ``robot``'s skill: its controls for this tick are set; wait for the next turn
        (after the physics has stepped)."""
        w = self._workers[robot]
        assert w.glet is not None and w.glet.parent is not None
        w.glet.parent.switch()
        if w.stop:
            raise Stopped(robot)

    def round(self) -> list[tuple[str, Any, BaseException | None]]:
        """Give every active robot one turn, in order; the robots whose skill ended in it, with
        what it returned or raised. The caller then steps the physics once."""
        ended = []
        for robot in sorted(self._workers):
            w = self._workers[robot]
            assert w.glet is not None
            w.glet.switch()
            if w.done:
                ended.append((robot, w.result, w.error))
        for robot, _, _ in ended:
            del self._workers[robot]
        return ended

    def _body(self, w: _Worker) -> None:
        try:
            w.result = w.fn()
        except BaseException as e:  # handed to the main loop
            w.error = e
        w.done = True

    def close(self) -> None:
        """Stop every robot's skill that is waiting for a turn (its tick raises Stopped); a
        skill that never had a turn does not start."""
        for robot in list(self._workers):
            w = self._workers.pop(robot)
            w.stop = True
            if w.glet:  # started and not ended
                w.glet.switch()
