"""`skillplan bench planning`: see planner/bench/planning/compare.py (the text of --help)."""

from __future__ import annotations

import argparse
import os

from planner.bench.planning import compare
from planner.bench.planning.compare import SIZES, measure_all, table
from planner.cli.common import EXIT_OK, command, say

ABOUT = "auto vs the Fast Downward driver vs the pyperplan command"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "planning", ABOUT, compare.__doc__)
    p.add_argument("--repeat", type=int, default=3, help="runs per measurement (median; default 3)")
    p.add_argument(
        "--timeout",
        type=float,
        default=120.0,
        metavar="S",
        help="limit per baseline run [s] (default 120)",
    )
    p.add_argument(
        "--max-size",
        type=int,
        default=len(SIZES),
        metavar="K",
        help=f"use the first K generated sizes (default {len(SIZES)})",
    )
    p.add_argument("--seed", type=int, default=1, help="generator seed (default 1)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    rows = measure_all(args.repeat, args.timeout, args.max_size, args.seed, say)
    print(table(rows))
    return EXIT_OK
