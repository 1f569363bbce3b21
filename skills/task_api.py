"""The paper's task API: plain functions acting on the robot of the active session.

```python
with task_session(ctx, on_result=commit):
    drive_to_station("warehouse")
    box = get_object_id("full rotor box", near="warehouse")
    pick_up(box)
    place("platform", 0.30, 0.55)
```
A skill that fails raises :class:`SkillFailed`, which carries the SkillResult.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

from domain.errors import SkillplanError, UnreachableError
from skills.context import SkillContext
from skills.library import get_skill
from skills.results import SkillResult

OnResult = Callable[[SkillResult], None]


class SkillFailed(UnreachableError):
    """A skill of a task script failed; ``result`` says which condition or step, and why."""

    def __init__(self, result: SkillResult) -> None:
        super().__init__(result.describe())
        self.result = result


class NoSession(SkillplanError):
    """A task function was called outside a task session."""


@dataclass
class _Active:
    ctx: SkillContext
    on_result: OnResult | None


_ACTIVE: ContextVar[_Active | None] = ContextVar("skillplan_task_session", default=None)


@contextlib.contextmanager
def task_session(ctx: SkillContext, on_result: OnResult | None = None) -> Iterator[SkillContext]:
    """Make ``ctx`` the robot the task functions act on; ``on_result`` sees every SkillResult."""
    token = _ACTIVE.set(_Active(ctx, on_result))
    try:
        yield ctx
    finally:
        _ACTIVE.reset(token)


def _active() -> _Active:
    active = _ACTIVE.get()
    if active is None:
        raise NoSession(
            "no active task session: run task scripts with `skillplan task SCENARIO FILE:FUNCTION`"
            " or inside skills.task_api.task_session(...)"
        )
    return active


def _run(skill_name: str, **inputs: Any) -> SkillResult:
    active = _active()
    skill = get_skill(skill_name)
    call = skill.bind(active.ctx, **inputs)
    result = skill.run(active.ctx, call)
    if active.on_result is not None:
        active.on_result(result)
    if not result.ok:
        raise SkillFailed(result)
    return result


def drive_to_station(station: str) -> SkillResult:
    """Drive the robot to a station (id or label)."""
    return _run("drive_to_station", station=station)


def get_object_id(label: str, near: str | None = None) -> str:
    """The id of an object with this id, label or kind, near a station (id or label) if given."""
    return _active().ctx.world.get_object_id(label, near=near)


def pick_up(object_id: str) -> SkillResult:
    """Pick up a previously detected object."""
    return _run("pick", object=object_id)


def place(surface: str, x: float | None = None, y: float | None = None) -> SkillResult:
    """Place the held object on a surface (id or label) at (x, y) [m] in the surface's frame;
    a free reachable spot is chosen when x and y are omitted."""
    return _run("place", surface=surface, x=x, y=y)


def scan() -> SkillResult:
    """Detect everything in view and update the world model."""
    return _run("scan")
