"""`skillplan export-pddl`: write domain.pddl and problem.pddl for a goal."""

from __future__ import annotations

import argparse
from pathlib import Path

from domain.pddl import build_problem, write_pddl
from planner.cli.common import EPILOG, EXIT_OK, add_goal, add_scenario, session_and_goal
from skills.library import planning_schemas


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export-pddl",
        help="write the PDDL domain and problem",
        description="Export the skills' conditions as a PDDL domain and the scenario + goal as a problem.",
        epilog=EPILOG,
    )
    add_scenario(p)
    add_goal(p)
    p.add_argument(
        "--out",
        required=True,
        type=Path,
        metavar="DIR",
        help="folder for domain.pddl and problem.pddl",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    session, goal = session_and_goal(args)
    export = build_problem(session.world, goal, planning_schemas(), session.robots)
    domain, problem = write_pddl(export, args.out)
    print(f"wrote {domain} and {problem}")
    return EXIT_OK
