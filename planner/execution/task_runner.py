"""Running a task script (a function of the task API) on one robot with a backend."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domain.errors import BadInputError
from domain.world.model import World
from skills.context import Backend, SkillContext
from skills.profile import RobotProfile
from skills.results import SkillResult
from skills.task_api import SkillFailed, task_session


@dataclass
class TaskOutcome:
    results: list[SkillResult] = field(default_factory=list)
    error: str = ""
    failed: SkillResult | None = None

    @property
    def ok(self) -> bool:
        return not self.error


def run_task(
    world: World,
    robot: str,
    profiles: Mapping[str, RobotProfile],
    backend: Backend,
    func: Callable[[], object],
    on_result: Callable[[SkillResult], None] | None = None,
) -> TaskOutcome:
    """Run ``func`` with ``robot`` as the acting robot; every SkillResult goes to ``on_result``."""
    outcome = TaskOutcome()
    ctx = SkillContext(world, robot, profiles[world.robot(robot).model], backend)

    def seen(result: SkillResult) -> None:
        outcome.results.append(result)
        if on_result is not None:
            on_result(result)

    try:
        with task_session(ctx, seen):
            func()
    except SkillFailed as e:
        outcome.error, outcome.failed = str(e), e.result
    return outcome


def load_function(target: str) -> Callable[[], Any]:
    """The function named by ``FILE:FUNCTION`` (a task script), or a BadInputError saying why not."""
    path_text, sep, name = target.rpartition(":")
    if not sep or not path_text or not name:
        raise BadInputError(
            f"expected FILE:FUNCTION, found {target!r} (e.g. examples/get_box_of_rotor_caps.py:get_box_of_rotor_caps)"
        )
    path = Path(path_text)
    if not path.is_file():
        raise BadInputError(f"task script {path} does not exist")
    spec = importlib.util.spec_from_file_location(f"skillplan_task_{path.stem}", path)
    if spec is None or spec.loader is None:
        raise BadInputError(f"{path} is not a Python file")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as e:
        raise BadInputError(f"{path} failed to load: {type(e).__name__}: {e}") from e
    func = getattr(module, name, None)
    if not callable(func):
        names = sorted(n for n, v in vars(module).items() if callable(v) and not n.startswith("_"))
        raise BadInputError(f"{path} has no function {name!r}; functions there: {', '.join(names)}")
    return func
