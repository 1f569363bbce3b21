"""The (problem, planner) jobs of a benchmark: the planner registry, each planner's command line,
and how a finished command's exit code, output and plan file become a status.

Planners (``BENCH_PLANNERS``):

- ``pyperplan``: the ``pyperplan -H hff -s gbf`` command on the PDDL files;
- ``fast-downward``: the Fast Downward driver, ``--alias lama-first``, on the PDDL files;
- ``fast-downward-opt``: the driver with ``--alias seq-opt-lmcut`` (optimal);
- ``auto``, ``up-pyperplan``, ``up-fast-downward``: skillplan's :func:`planner.planning.plan`
  in :mod:`planner.bench.planning.worker`, on the world and goal rebuilt from the manifest parameters.

Each job runs in its own folder holding copies of the domain and problem files (pyperplan writes
its plan next to the problem file).
"""

from __future__ import annotations

import json
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

import up_fast_downward

from planner.bench.planning.limits import Outcome
from planner.bench.planning.suite import Problem, Suite
from planner.errors import PlannerError

FD_DRIVER = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
PYPERPLAN = Path(sys.executable).parent / "pyperplan"
FD_UNSOLVABLE = {10, 11, 12}  # translate / search proved unsolvable, incomplete search exhausted
FD_MEMOUT = {20, 22, 24}  # translate / search out of memory (and time)
MEMORY_WORDS = (
    "memoryerror",
    "bad_alloc",
    "out of memory",
    "memory allocation",
    "cannot allocate",
    "failed to map segment",
)


class RunStatus(Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    CRASH = "crash"


@dataclass(frozen=True)
class Job:
    """One planner on one problem of a suite, run in ``workdir``."""

    suite: Suite
    problem: Problem
    planner: str
    workdir: Path
    timeout_s: float

    def prepare(self) -> None:
        self.workdir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(self.suite.path(self.problem.domain), self.workdir / "domain.pddl")
        shutil.copyfile(self.suite.path(self.problem.file), self.workdir / "problem.pddl")


@dataclass(frozen=True)
class BenchPlanner:
    """A planner of the benchmark: its command, where it writes its plan (relative to the job
    folder), and whether it reports through :mod:`planner.bench.planning.worker`."""

    name: str
    command: Callable[[Job], list[str]]
    plan_file: str
    worker: bool = False


def _fd(alias: str) -> Callable[[Job], list[str]]:
    def command(job: Job) -> list[str]:
        return [sys.executable, str(FD_DRIVER), "--plan-file", "plan.txt", "--alias", alias,
                "domain.pddl", "problem.pddl"]  # fmt: skip

    return command


def _pyperplan(job: Job) -> list[str]:
    return [str(PYPERPLAN), "-H", "hff", "-s", "gbf", "domain.pddl", "problem.pddl"]


def _worker(engine: str) -> Callable[[Job], list[str]]:
    def command(job: Job) -> list[str]:
        folder = str(job.suite.folder.resolve())
        return [sys.executable, "-m", "planner.bench.planning.worker", folder, job.problem.id, engine,
                f"{job.timeout_s:g}"]  # fmt: skip

    return command


BENCH_PLANNERS: dict[str, BenchPlanner] = {
    p.name: p
    for p in (
        BenchPlanner("pyperplan", _pyperplan, "problem.pddl.soln"),
        BenchPlanner("fast-downward", _fd("lama-first"), "plan.txt"),
        BenchPlanner("fast-downward-opt", _fd("seq-opt-lmcut"), "plan.txt"),
        BenchPlanner("auto", _worker("auto"), "plan.txt", worker=True),
        BenchPlanner("up-pyperplan", _worker("pyperplan"), "plan.txt", worker=True),
        BenchPlanner("up-fast-downward", _worker("fast-downward"), "plan.txt", worker=True),
    )
}
DEFAULT_PLANNERS = "pyperplan,fast-downward,fast-downward-opt,auto"


def parse_planners(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    for n in names:
        if n not in BENCH_PLANNERS:
            raise PlannerError(
                f"unknown planner {n!r} in --planners; choose from {', '.join(BENCH_PLANNERS)}"
            )
    if not names:
        raise PlannerError(f"--planners is empty; choose from {', '.join(BENCH_PLANNERS)}")
    return names


def status_of(job: Job, outcome: Outcome) -> RunStatus:
    """A finished job's status from its exit code, its stderr/stdout and its plan file."""
    if outcome.timed_out:
        return RunStatus.TIMEOUT
    spec = BENCH_PLANNERS[job.planner]
    if (job.workdir / spec.plan_file).is_file() and outcome.returncode == 0:
        return RunStatus.SOLVED
    text = _output(job.workdir).lower()
    if outcome.returncode in FD_MEMOUT or any(w in text for w in MEMORY_WORDS):
        return RunStatus.MEMOUT
    if _unsolvable(job, outcome.returncode, text):
        return RunStatus.UNSOLVABLE
    return RunStatus.CRASH


def _unsolvable(job: Job, code: int, text: str) -> bool:
    if job.planner == "pyperplan":
        return code == 0 and "no solution could be found" in text
    if BENCH_PLANNERS[job.planner].worker:
        return code == 11
    return code in FD_UNSOLVABLE


def _output(workdir: Path) -> str:
    parts = [workdir / "stderr.txt", workdir / "stdout.txt", workdir / "worker.json"]
    return "\n".join(p.read_text(errors="replace")[-20000:] for p in parts if p.is_file())


def worker_report(job: Job) -> dict[str, Any]:
    """What :mod:`planner.bench.planning.worker` wrote (empty for command planners or a killed worker)."""
    path = job.workdir / "worker.json"
    if not BENCH_PLANNERS[job.planner].worker or not path.is_file():
        return {}
    return dict(json.loads(path.read_text(encoding="utf-8")))
