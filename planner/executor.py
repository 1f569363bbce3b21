"""Plan -> execution with monitoring and replanning.

Each step runs through ``Skill.run()`` (preconditions on sensing, execution, postconditions on
sensing); the world model and a journal row are committed after every step. On a failed step the
executor perceives, replans for the same goal from the world as observed, and goes on, within a
replanning budget. It never loops forever.
"""

from __future__ import annotations

import logging
import random
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum

from domain.goal import Goal
from domain.journal import JournalEntry
from domain.store import WorldStore
from domain.world import World
from planner.planning import PlanResult, plan
from planner.trace import Trace
from skills.context import Backend, SkillContext
from skills.library import get_skill
from skills.profile import RobotProfile
from skills.results import SkillCall, SkillResult

log = logging.getLogger(__name__)


class RunStatus(Enum):
    SUCCEEDED = "succeeded"
    UNREACHABLE = "unreachable"  # no plan from the observed world
    FAILED = "failed"  # the replanning budget ran out


@dataclass(frozen=True)
class StepRecord:
    index: int  # 1-based over the whole run
    attempt: int  # which plan (0 = the first, 1 = after the first replan, ...)
    result: SkillResult


@dataclass(frozen=True)
class RunResult:
    status: RunStatus
    goal: Goal
    steps: tuple[StepRecord, ...]
    replans: int
    reached: tuple[str, ...]
    unmet: tuple[str, ...]
    message: str
    time_s: float
    plans: tuple[PlanResult, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return self.status is RunStatus.SUCCEEDED


Progress = Callable[[int, int, SkillCall, float], None]


@dataclass
class Executor:
    world: World  # the robots' world model; updated in place
    backend: Backend
    profiles: Mapping[str, RobotProfile]  # by model name
    robots: Sequence[str] | None = None
    planner: str = "auto"
    max_replans: int = 3
    store: WorldStore | None = None
    trace: Trace = field(default_factory=lambda: Trace(None))
    progress: Progress | None = None
    seed: int = 0

    def run(self, goal: Goal) -> RunResult:
        start = time.perf_counter()
        steps: list[StepRecord] = []
        plans: list[PlanResult] = []
        rng = random.Random(self.seed)
        replans, message = 0, ""
        while True:
            result = plan(self.world, goal, self.profiles, planner=self.planner, robots=self.robots)
            plans.append(result)
            self.trace.write("plan", attempt=replans, **result.to_json())
            if not result.solved:
                status, message = RunStatus.UNREACHABLE, result.message
                break
            failed = self._run_plan(result, replans, steps, rng, start)
            if failed is None and goal.holds(self.world):
                status, message = RunStatus.SUCCEEDED, "goal reached"
                break
            why = failed.describe() if failed else "goal not met after the plan"
            replans += 1
            if replans > self.max_replans:
                status = RunStatus.FAILED
                message = f"gave up after {self.max_replans} replans; last failure: {why}"
                break
            self.trace.write("replan", attempt=replans, reason=why)
            log.info("replanning (%d of %d): %s", replans, self.max_replans, why)
        reached = tuple(str(c) for c in goal.clauses if c.holds(self.world))
        unmet = tuple(str(c) for c in goal.unmet(self.world))
        elapsed = time.perf_counter() - start
        outcome = RunResult(
            status, goal, tuple(steps), replans, reached, unmet, message, elapsed, tuple(plans)
        )
        self.trace.write(
            "end",
            status=status.value,
            message=message,
            reached=list(reached),
            unmet=list(unmet),
            replans=replans,
        )
        return outcome

    def _run_plan(
        self,
        result: PlanResult,
        attempt: int,
        steps: list[StepRecord],
        rng: random.Random,
        start: float,
    ) -> SkillResult | None:
        """Run the plan's calls; the first failed SkillResult, or None when all succeeded."""
        for k, call in enumerate(result.calls, 1):
            if self.progress is not None:
                self.progress(k, len(result.calls), call, time.perf_counter() - start)
            robot = str(call.binding["robot"])
            profile = self.profiles[self.world.robot(robot).model]
            ctx = SkillContext(self.world, robot, profile, self.backend, rng)
            began = time.time()
            outcome = get_skill(call.skill).run(ctx, call)
            steps.append(StepRecord(len(steps) + 1, attempt, outcome))
            self._commit(outcome, began)
            if not outcome.ok:
                return outcome
        return None

    def _commit(self, outcome: SkillResult, began: float) -> None:
        for event in self.backend.drain_events():
            self.trace.write("fault", what=event)
        record = outcome.to_json()
        self.trace.write("step", **record)
        if self.store is not None:
            entry = JournalEntry(
                outcome.call.skill,
                outcome.call.binding,
                outcome.outcome.value,
                began,
                time.time(),
                detail=record,
                wall_s=outcome.duration_s,
            )
            self.store.commit(self.world, entry)
