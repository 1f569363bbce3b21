"""`skillplan bench perception`: image perception against the truth on both robots: position and
heading error (median, p95) by distance and by occlusion, missed and false detections, and the
time per detection. See planner.bench.sim.perception for the views and the truth."""

from __future__ import annotations

import argparse

from planner.cli.common import EXIT_OK, add_json, emit_json, say


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("perception", help="image perception against the truth", description=__doc__)
    p.add_argument("--views", type=int, default=40, help="views per robot (default 40)")
    p.add_argument("--seed", type=int, default=0, help="seed of the views and noise (default 0)")
    add_json(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from domain.errors import BadInputError
    from planner.bench.sim.perception import ROBOTS, format_table, run_views, summary

    if args.views < 1:
        raise BadInputError(f"--views must be >= 1, found {args.views}")
    views = []
    for robot in ROBOTS:
        say(f"{robot}: {args.views} views")
        views += run_views(robot, args.views, args.seed)
    figures = summary(views)
    if args.json:
        emit_json(figures)
    else:
        print(format_table(figures))
    return EXIT_OK
