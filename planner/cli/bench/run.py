"""`skillplan bench run SUITE_DIR|FAMILY --planners ... --timeout S --memory MB --jobs N --out DIR`

Runs every planner on every problem of a suite (a folder written by `skillplan bench export`, or
FAMILY[,FAMILY...]: a suite of those families is exported to DIR/suite first, with --sizes,
--seed and --unsolvable as for export). Each (problem, planner) is a subprocess limited to
--memory MB of address space and --timeout S of wall-clock time (the process group is killed);
a timeout, memout or crash is recorded and the run goes on. Every plan is checked by
unified-planning's sequential plan validator.

Writes to DIR (new or empty): results.csv, results.json, summary.txt, coverage.png,
time_vs_size.png and runs/<problem>-<planner>/ (each job's files and output). Prints the summary
(coverage, median and total time per planner) and auto against the best planner at each size.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from planner.bench.planning.harness import Bar, run_suite
from planner.bench.planning.jobs import parse_planners
from planner.bench.planning.plots import write_plots
from planner.bench.planning.report import auto_vs_best, summary, write_results
from planner.bench.planning.suite import MANIFEST, Suite, load_suite
from planner.cli.bench.export import add_suite_options, suite_from_args
from planner.cli.bench.jobs import add_job_options, check_job_args
from planner.cli.common import EXIT_OK, command, say

DEFAULT_TARGET = "logistics,multi-robot"


ABOUT = "run planners on a suite under time and memory limits; CSV, JSON, table, plots"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "run", ABOUT, __doc__)
    p.add_argument(
        "target",
        metavar="SUITE_DIR|FAMILY",
        nargs="?",
        default=DEFAULT_TARGET,
        help=f"a suite folder or family names, comma-separated (default {DEFAULT_TARGET})",
    )
    add_job_options(p, timeout_s=30.0, jobs_help="parallel jobs")
    add_suite_options(p, positional=False)
    p.set_defaults(run=run)


def _suite(args: argparse.Namespace) -> Suite:
    folder = Path(args.target)
    if (folder / MANIFEST).is_file():
        return load_suite(folder)
    if folder.is_dir() or "/" in args.target:
        return load_suite(folder)  # names the missing manifest
    return suite_from_args(args, args.target, args.out / "suite")


def run(args: argparse.Namespace) -> int:
    planners = parse_planners(args.planners)
    check_job_args(args)
    suite = _suite(args)
    args.out.mkdir(parents=True, exist_ok=True)
    say(
        f"{len(suite.problems)} problems x {len(planners)} planners, {args.jobs} at a time, "
        f"limits {args.timeout:g} s / {args.memory} MB"
    )
    rows = run_suite(
        suite, planners, args.out / "runs", timeout_s=args.timeout, memory_mb=args.memory,
        jobs=args.jobs, progress=Bar(),
    )  # fmt: skip
    meta = {
        "suite": str(suite.folder),
        "planners": list(planners),
        "timeout_s": args.timeout,
        "memory_mb": args.memory,
        "jobs": args.jobs,
    }
    write_results(rows, args.out, meta)
    text = summary(rows)
    versus = auto_vs_best(rows)
    (args.out / "summary.txt").write_text(text + "\n\n" + versus + "\n", encoding="utf-8")
    for path in write_plots(rows, args.out, args.timeout):
        say(f"wrote {path}")
    print(text)
    if versus:
        print()
        print(versus)
    return EXIT_OK
