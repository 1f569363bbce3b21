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
from planner.execution.checked_plan import CheckedPlan
from planner.planning import PLANNERS, PlanResult
from planner.planning.schedule import describe


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a goal (no execution)",
        description="Turn an operator's goal into a plan of skill calls. Every clause of the goal\n"
        "must hold when the plan ends, all at once (docs/goals.md).\n\n"
        "Before planning, every pick and place is checked on the robots' models as `run` checks\n"
        "it (payload, gripper opening, reach by IK, camera sight, a way on the floor; kinematics\n"
        "only, no physics step), so the plan shown is the run's first plan. --json lists what the\n"
        "check ruled out; a goal no acting robot can reach is refused naming the cause (exit 3).",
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
    p.add_argument(
        "--no-geometry",
        dest="geometry",
        action="store_false",
        help="skip the IK, sight and floor checks on the robots' models (pure symbolic studies);"
        " payload, gripper opening and reach shell still apply. The plan may then differ from"
        " the run's",
    )
    add_json(p)
    p.set_defaults(run=run)


def format_plan(result: PlanResult) -> str:
    lines = [f"goal: {' and '.join(result.goal.literals)}"]
    if result.chosen:
        lines.append("chosen: " + ", ".join(str(a) for a in result.chosen))
    if isinstance(result, CheckedPlan) and result.ruled_out:
        lines.append(f"ruled out ({len(result.ruled_out)}):")
        lines += [f"  {r.robot}: {r.kind} {r.target}: {r.reason}" for r in result.ruled_out]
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
    session = session_of(args)
    result = session.plan(
        args.goal, planner=args.planner, timeout_s=args.timeout, geometry=args.geometry
    )
    if args.json:
        emit_json(result.to_json())
    else:
        print(format_plan(result))
    return EXIT_OK if result.solved else EXIT_FAILED
