"""The one place where the console calls skillplan's planning and execution.

Plans and PDDL come from the Session API (``session.plan``, ``session.export_pddl``), the same
calls as `skillplan plan` and `export-pddl`. A run builds its backend, world store and executor
here (in the run's worker thread, with the console's live trace), with the options `skillplan
run` uses by default (parallel dispatch, the scenario recorded by reference).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from domain.goal import Goal
from domain.goal_explain import GoalExplanation, explain_goal
from domain.goal_parse import parse_goal
from domain.store import WorldStore
from domain.world import World
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor, Progress, RunResult, RunStatus
from planner.execution.run_dir import run_meta, write_json
from planner.execution.session import Session, open_session
from planner.execution.trace import Trace
from planner.planning import PlanResult
from scenarios.loader import scenario_ref
from skills.faults import FaultPlan


def open_scenario(source: str | Path, robot: str | None = None) -> Session:
    """The session of a scenario (a bundled name or a TOML path) and ``--robot`` choice."""
    return open_session(source, robot)


def goal_robot(session: Session) -> str | None:
    """The robot a goal is for: the acting robot when exactly one is chosen."""
    return session.robots[0] if session.robots and len(session.robots) == 1 else None


def parse(session: Session, text: str) -> Goal:
    return parse_goal(text, session.world, goal_robot(session))


def explain(session: Session, text: str) -> GoalExplanation:
    return explain_goal(text, session.world, goal_robot(session))


def plan_goal(session: Session, text: str, planner: str, timeout_s: float) -> PlanResult:
    """What `skillplan plan --json` prints for the goal (:meth:`Session.plan`)."""
    return session.plan(text, planner=planner, timeout_s=timeout_s)


def export_pddl(session: Session, text: str) -> tuple[str, str]:
    """(domain.pddl, problem.pddl) texts for the goal, as `skillplan export-pddl` writes them."""
    with tempfile.TemporaryDirectory(prefix="skillplan-pddl-") as tmp:
        domain, problem = session.export_pddl(tmp, text)
        return domain.read_text(encoding="utf-8"), problem.read_text(encoding="utf-8")


@dataclass(frozen=True)
class RunSpec:
    """What to run: the scenario ``source`` as run.json records it, and the run options."""

    source: str
    robot: str | None
    goal: str
    backend: str
    faults: str | None
    fault_plan: FaultPlan
    seed: int
    planner: str
    max_replans: int
    video: bool


class RunJob:
    """One run in its folder: backend, world store and executor, as `skillplan run` builds
    them (run.json, world.sqlite, trace.jsonl; keyframes and video with the sim backend)."""

    def __init__(
        self, session: Session, spec: RunSpec, run_dir: Path, trace: Trace, progress: Progress
    ) -> None:
        self.session, self.spec, self.run_dir = session, spec, run_dir
        self.goal = parse(session, spec.goal)
        video = run_dir / "video.mp4" if spec.video else None
        opts = BackendOptions(spec.fault_plan, spec.seed, run_dir, video)
        self.backend = make_backend(spec.backend, session.world.copy(), session.profiles, opts)
        meta = run_meta(
            scenario=scenario_ref(spec.source),
            robot=spec.robot,
            goal=spec.goal,
            backend=spec.backend,
            seed=spec.seed,
            faults=spec.faults,
            planner=spec.planner,
            max_replans=spec.max_replans,
            concurrency="parallel",
        )
        write_json(run_dir / "run.json", meta)
        self.store = WorldStore.create(run_dir / "world.sqlite", session.world, meta)
        self.executor = Executor(
            session.world,
            self.backend,
            session.profiles,
            session.robots,
            spec.planner,
            spec.max_replans,
            self.store,
            trace,
            progress,
            spec.seed,
            concurrency="parallel",  # as `skillplan run` by default
        )

    @property
    def world(self) -> World:
        """The robots' world model (belief), updated in place as steps commit."""
        return self.executor.world

    def execute(self) -> RunResult:
        """Run to the end; an exception raised by the progress callback (a stop) passes
        through after the last committed step, with the store and backend closed."""
        try:
            with self.store:
                return self.executor.run(self.goal)
        finally:
            self.backend.close()

    def stopped(self, message: str, time_s: float) -> RunResult:
        """The result of a run stopped between steps (reported with status "stopped")."""
        world, goal = self.world, self.goal
        replans = max((s.attempt for s in self.executor.steps), default=0)
        return RunResult(
            RunStatus.FAILED,
            goal,
            tuple(self.executor.steps),
            replans,
            tuple(str(c) for c in goal.clauses if c.holds(world)),
            tuple(str(c) for c in goal.unmet(world)),
            message,
            time_s,
        )
