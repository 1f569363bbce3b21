"""The one place where the console calls skillplan's planning and execution.

Plans, PDDL and runs come from the Session API (``session.plan``, ``session.export_pddl``,
``session.prepare_run``), the same calls as `skillplan plan`, `export-pddl` and `run`; a run is
made in its worker thread with the console's live trace.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from domain.goals.explain import GoalExplanation, explain_goal
from domain.goals.goal import Goal
from domain.goals.parse import parse_goal
from planner.execution.executor import Progress, RunResult, RunStatus
from planner.execution.options import RunOptions
from planner.execution.session import PreparedRun, Session, open_session
from planner.execution.trace import Trace
from planner.planning import PlanResult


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


def plan_goal(
    session: Session, text: str, planner: str, timeout_s: float, geometry: bool = True
) -> PlanResult:
    """What `skillplan plan --json` prints for the goal (:meth:`Session.plan`): the run's first
    plan, with what the feasibility check ruled out (``geometry``: `plan --no-geometry` when
    False)."""
    return session.plan(text, planner=planner, timeout_s=timeout_s, geometry=geometry)


def export_pddl(session: Session, text: str) -> tuple[str, str]:
    """(domain.pddl, problem.pddl) texts for the goal, as `skillplan export-pddl` writes them."""
    with tempfile.TemporaryDirectory(prefix="skillplan-pddl-") as tmp:
        domain, problem = session.export_pddl(tmp, text)
        return domain.read_text(encoding="utf-8"), problem.read_text(encoding="utf-8")


@dataclass(frozen=True)
class RunSpec:
    """What to run: the scenario ``source`` as run.json records it, the goal, the run options
    (without a folder: the console gives each run its own) and whether to record a video."""

    source: str
    robot: str | None
    goal: str
    options: RunOptions
    video: bool = False


def prepare_run(
    session: Session,
    spec: RunSpec,
    run_dir: Path,
    trace: Callable[[Path], Trace],
    progress: Progress,
) -> PreparedRun:
    """The run in its folder, made by :meth:`Session.prepare_run` as `skillplan run` makes it
    (run.json, world.sqlite; keyframes and video with the sim backend), with the console's
    live trace."""
    video = run_dir / "video.mp4" if spec.video else None
    options = spec.options.changed(run_dir=run_dir, video=video)
    return session.prepare_run(spec.goal, options, progress=progress, trace=trace)


def stopped(job: PreparedRun, message: str, time_s: float) -> RunResult:
    """The result of a run stopped between steps (reported with status "stopped")."""
    world, goal = job.world, job.goal
    replans = max((s.attempt for s in job.steps), default=0)
    dispatcher = job.executor.dispatcher
    return RunResult(
        RunStatus.FAILED,
        goal,
        tuple(job.steps),
        replans,
        tuple(str(c) for c in goal.clauses if c.holds(world)),
        tuple(str(c) for c in goal.unmet(world)),
        message,
        time_s,
        makespan_s=dispatcher.makespan_s,  # the steps that ran, first start to last end
        robot_contacts=dispatcher.contacts,
    )
