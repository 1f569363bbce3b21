"""Plan -> execution with monitoring and replanning.

Each step runs through ``Skill.run()`` (preconditions on sensing, execution, postconditions on
sensing); the world model and a journal row are committed after every step. On a failed step the
executor recovers: it perceives (a scan by the robot that failed), searches the other stations for
goal objects it no longer sees, replans for the same goal from the world as observed, and goes
on, within a replanning budget. The same failure twice at the same call makes the next attempt
take an alternative (the next grasp, another place spot). It never loops forever.
"""

from __future__ import annotations

import logging
import random
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING

from domain.goals.goal import Goal
from domain.store.journal import JournalEntry
from domain.store.world_store import WorldStore
from domain.world.model import World
from planner.execution.dispatch import Concurrency, Dispatcher
from planner.execution.feasibility import Feasibility
from planner.execution.recovery import Recovery
from planner.execution.resume import save_physics
from planner.execution.trace import Trace
from planner.planning import PlanResult, plan
from robots.sim.base.routes import MapRoutes
from skills.context import Backend, Guard, SkillContext
from skills.durations import RouteModel
from skills.effects import apply_effects
from skills.faults import Disturbance
from skills.library import get_skill
from skills.profile import RobotProfile
from skills.results import SkillCall, SkillResult

if TYPE_CHECKING:  # the fleet model's module imports OR-Tools: only when it plans
    from planner.planning.makespan import Objective

log = logging.getLogger(__name__)
LEAVE_M = 1.0  # [m] from its dock: a robot driving away has left the station


class RunStatus(Enum):
    SUCCEEDED = "succeeded"
    UNREACHABLE = "unreachable"  # no plan from the observed world
    FAILED = "failed"  # the replanning budget ran out


@dataclass(frozen=True)
class StepRecord:
    index: int  # 1-based over the whole run
    attempt: int  # which plan (0 = the first, 1 = after the first replan, ...)
    result: SkillResult
    start_s: float | None = None  # simulated start and end [s] (planner.execution.dispatch)
    end_s: float | None = None

    def to_json(self) -> dict[str, object]:
        return {
            "index": self.index,
            "attempt": self.attempt,
            "robot": self.result.call.binding.get("robot"),
            "start_s": None if self.start_s is None else round(self.start_s, 3),
            "end_s": None if self.end_s is None else round(self.end_s, 3),
            **self.result.to_json(),
        }


@dataclass(frozen=True)
class RunResult:
    status: RunStatus
    goal: Goal
    steps: tuple[StepRecord, ...]
    replans: int  # the replans made (at most the budget, max_replans)
    reached: tuple[str, ...]
    unmet: tuple[str, ...]
    message: str
    time_s: float
    plans: tuple[PlanResult, ...] = field(default=())
    replan_latency_s: tuple[float, ...] = ()  # world update + new plan, per replan [s]
    makespan_s: float = 0.0  # simulated, first step's start to last step's end [s]
    robot_contacts: int = 0  # physics ticks with robot-robot contact (sim, parallel)
    run_dir: Path | None = None  # the run folder (set by the session)

    @property
    def ok(self) -> bool:
        return self.status is RunStatus.SUCCEEDED

    def to_json(self) -> dict[str, object]:
        """What `skillplan run --json` prints and result.json holds."""
        return {
            "status": self.status.value,
            "goal": self.goal.literals,
            "reached": list(self.reached),
            "unmet": list(self.unmet),
            "replans": self.replans,
            "message": self.message,
            "time_s": round(self.time_s, 4),
            "makespan_s": round(self.makespan_s, 3),
            "robot_contacts": self.robot_contacts,
            "steps": [s.to_json() for s in self.steps],
            "run_dir": str(self.run_dir) if self.run_dir is not None else None,
        }


Progress = Callable[[int, int, SkillCall, float], None]


def gave_up(replans: int) -> str:
    """Why a run whose replanning budget is spent stops, with the replans it made."""
    if replans == 0:
        return "gave up at the first failure (no replanning allowed: --max-replans 0)"
    return f"gave up after {replans} replan{'s' if replans != 1 else ''}"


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
    steps: list[StepRecord] = field(default_factory=list)
    first_step: int = 0  # steps committed before this executor started (resume)
    concurrency: Concurrency = "sequential"  # "parallel": several robots at once
    # what auto's plans minimise: None: the makespan in parallel, the sum of durations in sequence
    objective: Objective | None = None
    routes: RouteModel = field(default_factory=MapRoutes)  # what planning times drives with
    committed: Callable[[StepRecord], None] | None = None  # told of each step once committed
    planned: Callable[[PlanResult], None] | None = None  # told of each plan made, before it runs
    last_plan: PlanResult | None = None  # the plan being run (or the last one made)
    # sim in parallel: a failure does not wait for the other robots' running steps; the replan
    # is made as if they had ended, and they run on into it (see Dispatcher.carry_failures)
    carry_failures: bool = True

    def __post_init__(self) -> None:
        self.dispatcher = Dispatcher(self, self.concurrency)
        self.dispatcher.carry_failures = (
            self.carry_failures and self.concurrency == "parallel" and self.backend.name == "sim"
        )
        self.backend.journal = self.journal_fault

    def journal_fault(self, d: Disturbance) -> None:
        """A fault fired: on record in the trace (on disk when this returns) before the backend
        changes the truth. after_step: the steps committed by then; the truth checkpointed with
        any later step has the change, a resume from an earlier one applies it again."""
        self.trace.write("fault", after_step=self.first_step + len(self.steps), **d.to_json())

    geometry: Feasibility | None = None  # reach and IK of every pick and place, before planning
    _told: set[str] = field(default_factory=set)

    def context(self, robot: str, attempt: int = 0, guard: Guard | None = None) -> SkillContext:
        profile = self.profiles[self.world.robot(robot).model]
        rng = random.Random(self.seed * 1000 + len(self.steps) + attempt)
        return SkillContext(self.world, robot, profile, self.backend, rng, attempt, guard)

    def run_call(self, call: SkillCall, attempt: int, alternative: int = 0) -> SkillResult:
        """Run one call and commit its outcome (world + journal + trace)."""
        began = time.time()
        skill, ctx = get_skill(call.skill), self.context(str(call.binding["robot"]), alternative)
        # beside the steps still running from a plan (sim), in their lockstep clock
        outcome = self.dispatcher.run_aside(ctx.robot, lambda: skill.run(ctx, call))
        if outcome is None:
            outcome = skill.run(ctx, call)
        self.commit_step(outcome, attempt, began)
        return outcome

    def announce(self, k: int, n: int, call: SkillCall, elapsed_s: float) -> None:
        """Step ``k`` of ``n`` is about to start: tell the progress callback (which may raise,
        to stop the run)."""
        if self.progress is not None:
            self.progress(k, n, call, elapsed_s)

    def record(self, event: str, **fields: object) -> None:
        """Write a trace event."""
        self.trace.write(event, **fields)

    def localise(self, robot: str, station: str) -> None:
        """Commit what ``robot``'s sensing says of where it is: in the sim, once its base is
        ``LEAVE_M`` or more from the dock of ``station``, the belief has it at its sensed pose,
        at no station. The symbolic backend's skills moved it already."""
        if self.backend.name != "sim":
            return
        here = self.backend.primitives(robot).base_pose()
        model = self.profiles[self.world.robot(robot).model].model
        if here.distance(model.base_at(self.world.stations[station].pose)) >= LEAVE_M:
            self.world.move_robot(robot, here, None)

    def commit_step(
        self,
        outcome: SkillResult,
        attempt: int,
        began: float,
        start_s: float | None = None,
        end_s: float | None = None,
    ) -> None:
        """Record a finished step and commit it (world + journal + trace) in one transaction."""
        index = self.first_step + len(self.steps) + 1
        self.steps.append(StepRecord(index, attempt, outcome, start_s, end_s))
        self._commit(outcome, began)
        if self.committed is not None:
            self.committed(self.steps[-1])

    def run(self, goal: Goal, hint: Sequence[SkillCall] = ()) -> RunResult:
        """Plan ``goal``, run it, recover and replan within the budget. hint: a plan to start
        the first plan from (the rest of a plan cut short for a changed goal: a fleet's
        orders, :mod:`planner.orders`); a replan starts from the plan it replaces."""
        start = time.perf_counter()
        plans: list[PlanResult] = []
        latencies: list[float] = []
        recovery = Recovery(self)
        seen: Counter[tuple[object, ...] | None] = Counter()  # by SkillResult.signature
        replans, message, alternative = 0, "", 0
        while True:
            t0 = time.perf_counter()
            self._check_geometry(goal)
            warm = plans[-1].calls if plans else hint
            result = self._plan(goal, self.seed + replans + alternative, warm)
            if not result.solved and recovery.search(goal, replans):
                result = self._plan(goal, self.seed + replans + alternative, warm)
            self.last_plan = result
            if replans:
                latencies.append(time.perf_counter() - t0 + recovery.last_scan_s)
            plans.append(result)
            self.trace.write("plan", attempt=replans, **result.to_json())
            if self.planned is not None:
                self.planned(result)
            if not result.solved:
                status, message = RunStatus.UNREACHABLE, recovery.explain(goal, result.message)
                message = "; ".join([*sorted(self._told), message])
                break
            failed = self.dispatcher.run_plan(result, replans, alternative)
            if failed is None and goal.holds(self.world):
                status, message = RunStatus.SUCCEEDED, "goal reached"
                break
            why = failed.describe() if failed else "goal not met after the plan"
            if replans >= self.max_replans:
                status, message = RunStatus.FAILED, f"{gave_up(replans)}; last failure: {why}"
                break
            stop = recovery.learn(failed)
            if stop is not None:
                status, message = RunStatus.FAILED, stop
                break
            replans += 1
            same = None if failed is None else failed.signature
            seen[same] += 1
            alternative = seen[same] - 1  # the same failure again: take the next alternative
            self.trace.write("replan", attempt=replans, reason=why, alternative=alternative)
            log.info("replanning (%d of %d): %s", replans, self.max_replans, why)
            t0 = time.perf_counter()
            recovery.perceive(failed)
            recovery.last_scan_s = time.perf_counter() - t0
        if self.dispatcher.sim:
            self.dispatcher.finish_carried()  # what still runs ends and commits
        return self._finish(goal, status, message, replans, start, plans, latencies)

    def _check_geometry(self, goal: Goal) -> None:
        """Reach and IK of every pick and place for every acting robot, as planner facts; what
        no robot can do for the goal is said before anything moves."""
        if self.geometry is None:
            sight = getattr(self.backend, "sight", None)
            self.geometry = Feasibility(
                self.profiles, getattr(self.backend, "reach_ik", None), sight
            )
        robots = list(self.robots) if self.robots is not None else sorted(self.world.robots)
        for message in self.geometry.apply(self.world, robots, goal):
            if message not in self._told:
                self._told.add(message)
                log.warning("%s", message)
                self.trace.write("infeasible", what=message)

    def _finish(
        self,
        goal: Goal,
        status: RunStatus,
        message: str,
        replans: int,
        start: float,
        plans: list[PlanResult],
        latencies: list[float],
    ) -> RunResult:
        reached = tuple(str(c) for c in goal.clauses if c.holds(self.world))
        unmet = tuple(str(c) for c in goal.unmet(self.world))
        elapsed = time.perf_counter() - start
        self.trace.write(
            "end",
            status=status.value,
            message=message,
            reached=list(reached),
            unmet=list(unmet),
            replans=replans,
        )
        return RunResult(
            status,
            goal,
            tuple(self.steps),
            replans,
            reached,
            unmet,
            message,
            elapsed,
            tuple(plans),
            tuple(latencies),
            self.dispatcher.makespan_s,
            self.dispatcher.contacts,
        )

    def _plan(self, goal: Goal, seed: int, hint: Sequence[SkillCall] = ()) -> PlanResult:
        """A plan of ``goal``; ``hint``: the plan being replaced, for the fleet model's warm
        start (what is left of it: the transports done are no longer in the goal's work)."""
        objective = self.objective or ("makespan" if self.concurrency == "parallel" else "cost")
        return plan(
            self._expected(),
            goal,
            self.profiles,
            routes=self.routes,
            planner=self.planner,
            robots=self.robots,
            seed=seed,
            objective=objective,
            hint=hint,
        )

    def _expected(self) -> World:
        """The world to plan from: the belief, or, while steps of an earlier plan still run
        (the sim after a failure), a copy of it with their declared effects, as if they had
        ended (their robots start the plan where those steps leave them)."""
        carried = self.dispatcher.carried
        if not carried or not self.dispatcher.sim:  # the symbolic clock applied them already
            return self.world
        world = self.world.copy()
        for call in carried:
            apply_effects(world, get_skill(call.skill).schema(call.schema), call, self.profiles)
        return world

    def _commit(self, outcome: SkillResult, began: float) -> None:
        for seen in getattr(self.backend, "drain_detections", list)():  # sim with images
            self.trace.write("detection", **seen)
        record = outcome.to_json()
        self.trace.write("step", **record)
        if self.store is not None:
            save_physics(self.backend, self.store)  # the truth first, then the belief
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
