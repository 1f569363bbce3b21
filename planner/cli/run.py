"""`skillplan run`: plan and execute a goal with monitoring and replanning."""

from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path

from domain.errors import BadInputError
from planner.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    GOAL_EPILOG,
    add_goal,
    add_json,
    add_scenario,
    add_video,
    emit_json,
    say,
    session_of,
)
from planner.execution.backends import BACKENDS, DEFAULT_BACKEND, PERCEPTION
from planner.execution.dispatch import CONCURRENCY
from planner.execution.executor import RunResult
from planner.execution.options import RunOptions
from planner.execution.session import resume_run
from planner.planning import PLANNERS
from skills.faults import FAULTS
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
        epilog=GOAL_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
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
    p.add_argument(
        "--concurrency",
        default="parallel",
        choices=CONCURRENCY,
        help="parallel: robots run their steps at the same time, by the plan's partial order, "
        "on a plan of least makespan; sequential: one step at a time, on a plan of least sum of "
        "durations (default parallel)",
    )
    p.add_argument(
        "--perception",
        default="images",
        choices=PERCEPTION,
        help="how the sim backend's robots see: images (objects fitted to rendered depth images) "
        "or geometric (true poses through field-of-view and occlusion checks, with noise) "
        "(default images)",
    )
    add_video(p)
    add_json(p)
    p.set_defaults(run=run)


def options_of(args: argparse.Namespace) -> RunOptions:
    """The run options of the command line (each flag's dest is the option's name)."""
    return RunOptions(**{f.name: getattr(args, f.name) for f in fields(RunOptions)})


def run(args: argparse.Namespace) -> int:
    options = options_of(args)  # bad options are said before anything else
    if args.resume is not None:
        say(f"resuming {args.resume}")
        result = resume_run(args.resume, video=args.video, progress=_progress)
    elif args.scenario is None or args.goal is None:
        raise BadInputError("give SCENARIO and --goal TEXT, or --resume RUN_DIR")
    else:
        result = session_of(args).run(args.goal, options, progress=_progress)
    if args.json:
        emit_json(result.to_json())
    else:
        print(format_result(result))
    return EXIT_OK if result.ok else EXIT_FAILED


def _progress(k: int, n: int, call: SkillCall, elapsed: float) -> None:
    say(f"[step {k}/{n}] {call}  ({elapsed:.1f} s)")


def format_result(result: RunResult) -> str:
    lines = [f"{result.status.value}: {result.message}"]
    for s in result.steps:
        lines.append(f"  {s.index}. {s.result.describe()}")
    if result.unmet:
        lines.append("not reached: " + ", ".join(result.unmet))
    lines.append(f"makespan: {result.makespan_s:.1f} s (simulated)")
    lines.append(f"replans: {result.replans}; run folder: {result.run_dir}")
    return "\n".join(lines)
