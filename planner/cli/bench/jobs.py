"""The options `bench run` and `bench lab` share: planners, per-job limits, parallel jobs, --out."""

from __future__ import annotations

import argparse
from pathlib import Path

from domain.errors import BadInputError
from planner.bench.planning.jobs import BENCH_PLANNERS, DEFAULT_PLANNERS


def add_job_options(p: argparse.ArgumentParser, timeout_s: float, jobs_help: str) -> None:
    p.add_argument(
        "--planners",
        default=DEFAULT_PLANNERS,
        help=f"comma-separated, from {', '.join(BENCH_PLANNERS)} (default {DEFAULT_PLANNERS})",
    )
    p.add_argument(
        "--timeout", type=float, default=timeout_s, metavar="S", help=f"per job [s] ({timeout_s:g})"
    )
    p.add_argument("--memory", type=int, default=2048, metavar="MB", help="per job [MB] (2048)")
    p.add_argument("--jobs", type=int, default=2, metavar="N", help=f"{jobs_help} (default 2)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="a new or empty folder")


def check_job_args(args: argparse.Namespace) -> None:
    """Positive limits and a new or empty --out, before anything runs."""
    if args.timeout <= 0 or args.memory <= 0 or args.jobs <= 0:
        raise BadInputError(
            f"--timeout {args.timeout:g}, --memory {args.memory}, --jobs {args.jobs}: "
            "each must be positive"
        )
    if args.out.exists() and (not args.out.is_dir() or any(args.out.iterdir())):
        raise BadInputError(f"--out {args.out} is not an empty folder; give a new or empty one")
