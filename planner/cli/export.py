"""`skillplan export-pddl`: write domain.pddl and problem.pddl for a goal."""

from __future__ import annotations

import argparse
from pathlib import Path

from planner.cli.common import EPILOG, EXIT_OK, add_goal, add_scenario, session_of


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
    p.add_argument(
        "--temporal",
        action="store_true",
        help="PDDL 2.1: durative actions with the skills' durations (what --planner temporal solves)",
    )
    p.add_argument(
        "--no-geometry",
        dest="geometry",
        action="store_false",
        help="leave out the IK, sight and floor checks on the robots' models (as `plan"
        " --no-geometry`); payload, gripper opening and reach shell still apply",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    domain, problem = session_of(args).export_pddl(
        args.out, args.goal, temporal=args.temporal, geometry=args.geometry
    )
    print(f"wrote {domain} and {problem}")
    return EXIT_OK
