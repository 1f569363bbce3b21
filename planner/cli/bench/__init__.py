"""`skillplan bench ...`: benchmarks (not timed tests), each printing a table of ratios."""

from __future__ import annotations

import argparse

from planner.cli.bench import (
    export,
    fleet,
    lab,
    layouts,
    makespan,
    orders,
    perception,
    planning,
    primitives,
    reliability,
    render,
    run,
    trials,
)

BENCHES = (
    planning, trials, reliability, layouts, primitives, render, export, run, lab, makespan,
    perception, fleet, orders,
)  # fmt: skip


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="run a benchmark",
        description="Benchmarks: tables measured side by side in one run.",
    )
    inner = p.add_subparsers(dest="bench", metavar="BENCH", required=True)
    for bench in BENCHES:
        bench.add_parser(inner)
