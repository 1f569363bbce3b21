"""Running a task script (a function of the task API) on one robot with a backend."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from domain.world import World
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
