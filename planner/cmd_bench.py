"""`skillplan bench ...`: benchmarks (not timed tests), each printing a table of ratios."""

from __future__ import annotations

import argparse

from planner import (
    bench_export,
    bench_lab,
    bench_planning,
    bench_reliability,
    bench_run,
    bench_trials,
    cmd_bench_primitives,
)

BENCHES = (
    bench_planning,
    bench_trials,
    bench_reliability,
    cmd_bench_primitives,
    bench_export,
    bench_run,
    bench_lab,
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="run a benchmark",
        description="Benchmarks: tables measured side by side in one run.",
    )
    inner = p.add_subparsers(dest="bench", metavar="BENCH", required=True)
    for bench in BENCHES:
        bench.add_parser(inner)
