"""`skillplan plan`: goal text -> a numbered plan of skill calls."""

from __future__ import annotations

import argparse

from planner.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    GOAL_EPILOG,
    add_goal,
    add_json,
    add_scenario,
    emit_json,
    session_of,
)
from planner.planning import PLANNERS, PlanResult
from planner.planning.schedule import describe


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a goal (no execution)",
        description="Turn an operator's goal into a plan of skill calls. Every clause of the goal"
        " must hold when the plan ends, all at once (docs/goals.md).",
        epilog=GOAL_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_scenario(p)
    add_goal(p)
    p.add_argument(
        "--planner",
        default="auto",
        choices=PLANNERS,
        help="planner (default auto: grounded from the world model, searched in process or by the"
        " Fast Downward search binary; the others plan through the PDDL export)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="planning time limit [s] (default 60)",
    )
    add_json(p)
    p.set_defaults(run=run)


def format_plan(result: PlanResult) -> str:
    lines = [f"goal: {' and '.join(result.goal.literals)}"]
    if result.chosen:
        lines.append("chosen: " + ", ".join(str(a) for a in result.chosen))
    if not result.solved:
        lines.append(f"{result.status.value}: {result.message}")
        return "\n".join(lines)
    lines.append(
        f"plan ({len(result.calls)} steps, {result.planner}, {result.time_s * 1000:.0f} ms):"
    )
    lines += [f"  {k}. {call}" for k, call in enumerate(result.calls, 1)]
    if result.schedule is not None and result.calls:
        lines += describe(result.schedule)
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    result = session_of(args).plan(args.goal, planner=args.planner, timeout_s=args.timeout)
    if args.json:
        emit_json(result.to_json())
    else:
        print(format_plan(result))
    return EXIT_OK if result.solved else EXIT_FAILED
