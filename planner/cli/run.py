"""`skillplan run`: plan and execute a goal with monitoring and replanning."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from domain.errors import BadInputError
from domain.goal import Goal
from domain.goal_parse import parse_goal
from domain.store import WorldStore
from planner.cli.common import (
    EPILOG,
    EXIT_FAILED,
    EXIT_OK,
    add_goal,
    add_json,
    add_scenario,
    add_video,
    emit_json,
    say,
    session_and_goal,
)
from planner.execution.backends import BACKENDS, DEFAULT_BACKEND, BackendOptions, make_backend
from planner.execution.executor import Executor, RunResult
from planner.execution.resume import (
    open_run_folder,
    open_store,
    restore_physics,
    resumed_faults,
)
from planner.execution.run_dir import new_run_dir, run_meta, write_json
from planner.execution.session import Session, open_session
from planner.execution.trace import Trace
from planner.planning import PLANNERS
from skills.context import Backend
from skills.faults import FAULTS, parse_faults
from skills.results import SkillCall

FAULT_HELP = (
    "faults to inject, comma-separated KIND[@WHEN]: WHEN is a step number (at the first step at or after it "
    "where the fault applies), a skill name (at its first call), or absent (a step drawn from --seed). "
    "Kinds: "
    + "; ".join(f"{k} ({skill}: {what})" for k, (skill, what) in FAULTS.items())
    + ". Example: --faults grasp_slip@2,object_displaced@pick"
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "run",
        help="plan and execute a goal",
        description="Plan a goal and execute it, checking every condition and replanning on failure.",
        epilog=EPILOG,
    )
    add_scenario(p, optional=True)
    add_goal(p, optional=True)
    p.add_argument(
        "--backend",
        default=DEFAULT_BACKEND,
        choices=sorted(BACKENDS),
        help=f"execution backend (default {DEFAULT_BACKEND})",
    )
    p.add_argument(
        "--planner", default="auto", choices=PLANNERS, help="planner engine (default: auto)"
    )
    p.add_argument("--faults", metavar="SPEC", help=FAULT_HELP)
    p.add_argument(
        "--seed", type=int, default=0, help="seed for faults, noise and sampling (default 0)"
    )
    p.add_argument(
        "--max-replans", type=int, default=3, metavar="N", help="replanning budget (default 3)"
    )
    p.add_argument(
        "--run-dir", type=Path, metavar="DIR", help="run folder (default runs/SCENARIO-TIME)"
    )
    p.add_argument(
        "--resume",
        type=Path,
        metavar="RUN_DIR",
        help="continue a crashed or interrupted run from its last committed step (same goal, backend and faults)",
    )
    add_video(p)
    add_json(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.max_replans < 0:
        raise BadInputError(f"--max-replans must be >= 0, found {args.max_replans}")
    if args.resume is not None:
        return _resume(args)
    if args.scenario is None or args.goal is None:
        raise BadInputError("give SCENARIO and --goal TEXT, or --resume RUN_DIR")
    session, goal = session_and_goal(args)
    faults = parse_faults(args.faults, args.seed)
    run_dir = new_run_dir(args.run_dir, args.scenario)
    backend = make_backend(
        args.backend,
        session.world.copy(),
        session.profiles,
        BackendOptions(faults, args.seed, run_dir, args.video),
    )
    meta = run_meta(
        scenario=args.scenario,
        robot=args.robot,
        goal=args.goal,
        backend=args.backend,
        seed=args.seed,
        faults=args.faults,
        planner=args.planner,
        max_replans=args.max_replans,
    )
    write_json(run_dir / "run.json", meta)
    store = WorldStore.create(run_dir / "world.sqlite", session.world, meta)
    return _execute(args, session, goal, backend, store, run_dir, 0)


def _resume(args: argparse.Namespace) -> int:
    folder = open_run_folder(args.resume)
    meta = folder.meta
    session = open_session(meta["scenario"], meta.get("robot"))
    store = open_store(folder)
    world = store.world()
    session = replace(session, world=world)
    robot = session.robots[0] if session.robots and len(session.robots) == 1 else None
    goal = parse_goal(meta["goal"], world, robot)
    seed = int(meta.get("seed", 0))
    opts = BackendOptions(resumed_faults(folder), seed + store.last_step(), folder.path, args.video)
    backend = make_backend(meta["backend"], world.copy(), session.profiles, opts)
    truth = restore_physics(backend, folder, store.last_step())
    say(
        f"resuming {folder.path} after step {store.last_step()}"
        + (" (physics restored)" if truth else "")
    )
    args.planner, args.seed = meta.get("planner", args.planner), seed
    return _execute(args, session, goal, backend, store, folder.path, store.last_step())


def _execute(
    args: argparse.Namespace,
    session: Session,
    goal: Goal,
    backend: Backend,
    store: WorldStore,
    run_dir: Path,
    first_step: int,
) -> int:
    trace = Trace(run_dir / "trace.jsonl")
    if first_step:
        trace.write("resume", after_step=first_step)
    try:
        with store:
            executor = Executor(
                session.world,
                backend,
                session.profiles,
                session.robots,
                args.planner,
                args.max_replans,
                store,
                trace,
                _progress,
                args.seed,
                first_step=first_step,
            )
            result = executor.run(goal)
    finally:
        backend.close()
        trace.close()
    write_json(run_dir / "result.json", result_json(result, run_dir))
    if args.json:
        emit_json(result_json(result, run_dir))
    else:
        print(format_result(result, run_dir))
    return EXIT_OK if result.ok else EXIT_FAILED


def _progress(k: int, n: int, call: SkillCall, elapsed: float) -> None:
    say(f"[step {k}/{n}] {call}  ({elapsed:.1f} s)")


def result_json(result: RunResult, run_dir: Path) -> dict[str, object]:
    return {
        "status": result.status.value,
        "goal": result.goal.literals,
        "reached": list(result.reached),
        "unmet": list(result.unmet),
        "replans": result.replans,
        "message": result.message,
        "time_s": round(result.time_s, 4),
        "steps": [
            {"index": s.index, "attempt": s.attempt, **s.result.to_json()} for s in result.steps
        ],
        "run_dir": str(run_dir),
    }


def format_result(result: RunResult, run_dir: Path) -> str:
    lines = [f"{result.status.value}: {result.message}"]
    for s in result.steps:
        lines.append(f"  {s.index}. {s.result.describe()}")
    if result.unmet:
        lines.append("not reached: " + ", ".join(result.unmet))
    lines.append(f"replans: {result.replans}; run folder: {run_dir}")
    return "\n".join(lines)
