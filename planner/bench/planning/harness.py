"""Run every (problem, planner) job of a suite under limits, in parallel, and validate each plan.

A job is one subprocess (see :mod:`planner.bench.planning.limits`); a planner that crashes, runs out of
memory or time is a row with that status, never an exception. ``time_s`` is the wall time of the
planner's process [s], except for the worker planners (``auto``, ``up-*``), where it is the
in-process planning time the worker measured (what a running skillplan waits; interpreter
start-up excluded; ``wall_s`` keeps the process time).
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from planner.bench.planning.jobs import BENCH_PLANNERS, Job, RunStatus, status_of, worker_report
from planner.bench.planning.limits import run_limited
from planner.bench.planning.suite import Suite
from planner.bench.planning.validate import plan_steps, validate

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Row:
    """The result of one job. ``valid``: the validator's verdict on the plan (None: no plan).
    ``solved``: a plan was found and the validator accepts it."""

    problem: str
    family: str
    size: str
    ground_size: int
    solvable: bool
    planner: str
    engine: str
    status: str
    valid: bool | None
    time_s: float
    wall_s: float
    peak_mb: float
    plan_length: int | None
    returncode: int

    @property
    def solved(self) -> bool:
        return self.status == RunStatus.SOLVED.value and self.valid is True

    def to_json(self) -> dict[str, object]:
        return asdict(self)


Progress = Callable[[int, int, Row], None]


def run_job(job: Job, memory_mb: int) -> Row:
    """Run one job under ``memory_mb`` [MB] and ``job.timeout_s`` [s]; validate its plan."""
    job.prepare()
    spec = BENCH_PLANNERS[job.planner]
    outcome = run_limited(spec.command(job), job.workdir, job.timeout_s, memory_mb)
    status = status_of(job, outcome)
    report = worker_report(job)
    valid, length = None, None
    if status is RunStatus.SOLVED:
        text = (job.workdir / spec.plan_file).read_text(encoding="utf-8")
        valid = validate(job.workdir / "domain.pddl", job.workdir / "problem.pddl", text)
        length = len(plan_steps(text))
    time_s = float(report["time_s"]) if "time_s" in report else outcome.wall_s
    p = job.problem
    return Row(
        p.id, p.family, p.size, p.ground_size, p.solvable, job.planner,
        str(report.get("engine", job.planner)), status.value, valid,
        round(time_s, 4), round(outcome.wall_s, 4), round(outcome.peak_mb, 1), length,
        outcome.returncode,
    )  # fmt: skip


def run_suite(
    suite: Suite,
    planners: Sequence[str],
    work: Path,
    *,
    timeout_s: float,
    memory_mb: int,
    jobs: int,
    progress: Progress | None = None,
) -> list[Row]:
    """Every planner on every problem, ``jobs`` at a time; rows in (problem, planner) order."""
    todo = [
        Job(suite, p, name, work / f"{p.id}-{name}", timeout_s)
        for p in suite.problems
        for name in planners
    ]
    rows: list[Row] = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(run_job, job, memory_mb) for job in todo]
        for fut in as_completed(futures):
            rows.append(fut.result())
            if progress is not None:
                progress(len(rows), len(todo), rows[-1])
    order = {name: k for k, name in enumerate(planners)}
    return sorted(rows, key=lambda r: (r.problem, order[r.planner]))


class Bar:
    """A progress bar on stderr (one line per job when stderr is not a terminal)."""

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.tty = sys.stderr.isatty()

    def __call__(self, done: int, total: int, row: Row) -> None:
        filled = int(30 * done / total)
        bar = "#" * filled + "." * (30 - filled)
        line = (
            f"[{bar}] {done}/{total} {time.perf_counter() - self.t0:6.1f}s  "
            f"{row.problem} {row.planner}: {row.status} {row.time_s:.2f}s"
        )
        end = "\r" if self.tty and done < total else "\n"
        sys.stderr.write(line.ljust(100) + end if self.tty else line + "\n")
        sys.stderr.flush()
