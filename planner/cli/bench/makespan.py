"""`skillplan bench makespan`: planned and executed makespan of multi-robot goals, parallel
against sequential execution of the same goal (the parallel run's plan one step at a time, and
a plan of least sum of durations, as `run --concurrency sequential` plans), and against a lower
bound (see
planner/bench/sim/makespan.py), on the bundled goals and on generated 2- and 3-robot problems;
a table and a Gantt chart (PNG) of the first run."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

from domain.errors import BadInputError
from planner.bench.sim.makespan import Row, format_table, gantt, problems, run_all, timeline
from planner.cli.common import EXIT_FAILED, EXIT_OK, command, say

ABOUT = "planned vs executed makespan, parallel vs sequential, against a lower bound"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "makespan", ABOUT, __doc__)
    p.add_argument(
        "--backend",
        default="symbolic",
        choices=("symbolic", "sim"),
        help="execution backend (default symbolic: estimated durations; sim: physics)",
    )
    p.add_argument("--generated", type=int, default=20, help="generated problems (default 20)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument("--bundled-only", action="store_true", help="only the bundled goals")
    p.add_argument("--generated-only", action="store_true", help="only the generated problems")
    p.add_argument(
        "--gantt", type=Path, default=Path("makespan_gantt.png"), help="Gantt chart PNG path"
    )
    p.add_argument("--out", type=Path, help="write results.json (rows and parallel timelines) here")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.generated < 0:
        raise BadInputError(f"--generated must be >= 0, found {args.generated}")
    if args.bundled_only and args.generated_only:
        raise BadInputError("give --bundled-only or --generated-only, not both")
    n = 0 if args.bundled_only else args.generated
    items = list(problems(n, args.seed, bundled=not args.generated_only))

    def progress(k: int, n: int, row: Row) -> None:
        say(
            f"[{k}/{n}] {row.problem}: parallel {row.parallel_s:.1f} s, sequential "
            f"{row.sequential_s:.1f} s (own plan {row.own_s:.1f} s)"
        )

    rows, runs = run_all(items, args.backend, args.seed, progress)
    print(format_table(rows))
    if runs:
        say(f"Gantt chart: {gantt(runs[0], args.gantt, items[0].name[:60])}")
    if args.out is not None:
        data = [
            {**asdict(r), "goal": p.goal, "timeline": timeline(run)}
            for r, p, run in zip(rows, items, runs, strict=True)
        ]
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "results.json").write_text(json.dumps(data, indent=1))
    return EXIT_OK if all(r.ok and r.contacts == 0 for r in rows) else EXIT_FAILED
