"""`skillplan bench layouts [--layouts N] [--seed S] [--jobs N] [--concurrency C] [--out DIR]`

Random goals on random layouts in the physics: each layout (2-6 stations facing any direction,
tables 0.6-0.9 m high, pillars, 1-3 robots of both models, 2-8 parts) passes the load-time checks
or is counted as rejected; its goal (one or two "part on table" clauses) runs on the sim backend
with monitoring and replanning, its robots dispatched as `skillplan run` does (parallel by
default). Prints the success rate on accepted layouts, failures by cause,
and the objects lost or duplicated counted in the physics (the truth). Writes DIR/layouts.csv
(one row per layout) and DIR/layout-SEED.toml (each layout as a scenario file: `skillplan run
DIR/layout-SEED.toml --goal ...` reproduces a job). The same jobs run as a Downward Lab
experiment with `--lab` (see docs/benchmarks.md, "Downward Lab").
"""

from __future__ import annotations

import argparse
from pathlib import Path

from domain.errors import BadInputError
from planner.bench.sim.layouts import LayoutJob, format_table, passed, run_job, write_csv
from planner.bench.sim.pool import in_processes
from planner.cli.common import EXIT_FAILED, EXIT_OK, command, say
from planner.execution.dispatch import CONCURRENCY


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "layouts", "random goals on random layouts in the physics", __doc__)
    p.add_argument("--layouts", type=int, default=40, metavar="N", help="layouts (default 40)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="first seed (default 0)")
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="worker processes (default 2)")
    p.add_argument(
        "--concurrency",
        default="parallel",
        choices=CONCURRENCY,
        help="how each goal's robots are dispatched, as in `skillplan run` (default parallel)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("bench-layouts"),
        metavar="DIR",
        help="(default bench-layouts)",
    )
    p.add_argument(
        "--lab",
        action="store_true",
        help="run the same jobs as a Downward Lab experiment (DIR/experiment.py; Slurm: docs/benchmarks.md)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.layouts <= 0 or args.jobs <= 0:
        raise BadInputError("--layouts and --jobs must be >= 1")
    if args.out.exists() and (not args.out.is_dir() or any(args.out.iterdir())):
        raise BadInputError(f"--out {args.out} exists and is not empty; give a new folder")
    args.out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.seed, args.seed + args.layouts))
    if args.lab:
        return _lab(args, seeds)
    jobs: list[LayoutJob] = []
    work = [(s, str(args.out), args.concurrency) for s in seeds]
    for job in in_processes(run_job, work, args.jobs):
        jobs.append(job)
        mark = "ok" if job.ok else f"FAILED ({job.cause}): {job.message}"
        say(f"[{len(jobs)}/{len(seeds)}] layout {job.seed} '{job.goal}': {job.status}; {mark}")
    write_csv(jobs, args.out / "layouts.csv")
    table = format_table(jobs)
    (args.out / "summary.txt").write_text(table + "\n", encoding="utf-8")
    print(table)
    return EXIT_OK if passed(jobs) else EXIT_FAILED


def _lab(args: argparse.Namespace, seeds: list[int]) -> int:
    from planner.bench.planning.lab import STEPS, run_steps
    from planner.bench.sim.layouts_lab import write_script

    script = write_script(args.out, seeds, args.jobs, args.concurrency)
    say(f"wrote {script}; running steps {' '.join(STEPS)}")
    code = run_steps(script)
    summary = args.out / "summary.txt"
    if code != 0 or not summary.is_file():
        say(f"lab experiment failed (exit {code}); see {args.out / 'exp'}")
        return EXIT_FAILED
    print(summary.read_text(encoding="utf-8"), end="")
    return EXIT_OK
