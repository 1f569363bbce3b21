"""`skillplan bench lab SUITE_DIR --out DIR`: the same (problem, planner) jobs as `bench run`, as a
Downward Lab experiment (the ``lab`` package).

The command writes ``DIR/experiment.py``, a lab experiment script whose only machine-specific line
is ``ENVIRONMENT = LocalEnvironment(...)``, and runs its steps ``build start parse fetch
summarize`` locally. Each lab run is one job (``python -m planner.bench.planning.lab job ...``:
the same limits, status rules and plan validation as `bench run`); ``summarize`` writes
results.csv, results.json, summary.txt and the plots into DIR. On a Slurm cluster, replace the
ENVIRONMENT line by a ``SlurmEnvironment`` subclass (see docs/benchmarks.md, "Downward Lab").
"""

from __future__ import annotations

import argparse
from pathlib import Path

from planner.bench.planning.jobs import parse_planners
from planner.bench.planning.lab import STEPS, run_steps, write_script
from planner.bench.planning.suite import load_suite
from planner.cli.bench.jobs import add_job_options, check_job_args
from planner.cli.common import EXIT_FAILED, EXIT_OK, command, say

ABOUT = "run a suite as a Downward Lab experiment (locally; Slurm: see docs/benchmarks.md)"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "lab", ABOUT, __doc__)
    p.add_argument("suite", type=Path, metavar="SUITE_DIR", help="a folder from `bench export`")
    add_job_options(p, timeout_s=60.0, jobs_help="lab processes")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    planners = parse_planners(args.planners)
    check_job_args(args)
    load_suite(args.suite)  # a clear error before lab starts
    args.out.mkdir(parents=True, exist_ok=True)
    script = write_script(args.out, args.suite, planners, args.jobs, args.timeout, args.memory)
    say(f"wrote {script}; running steps {' '.join(STEPS)}")
    code = run_steps(script)
    if code != 0 or not (args.out / "summary.txt").is_file():
        say(f"lab experiment failed (exit {code}); see {args.out / 'exp'}")
        return EXIT_FAILED
    print((args.out / "summary.txt").read_text(encoding="utf-8"), end="")
    return EXIT_OK
