"""`skillplan bench layouts --lab`: the same layout jobs as a Downward Lab experiment.

``DIR/experiment.py`` has one lab run per layout seed; each run executes ``python -m
planner.bench.sim.layouts_lab job SEED CONCURRENCY``, i.e. :func:`planner.bench.sim.layouts.run_job` (the same
layout, goal, physics and audit as the local `bench layouts`), and writes ``row.json``, which a lab
parser turns into the run's properties. ``summarize`` writes layouts.csv and summary.txt into DIR
from the fetched properties. Locally the steps run with ``LocalEnvironment``; on a Slurm cluster
change only the ``ENVIRONMENT`` line (see docs/benchmarks.md, "Downward Lab").
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from lab.environments import Environment
from lab.experiment import Experiment

from planner.bench.planning.lab import (
    PLACES,
    ROW,
    add_steps,
    name_run,
    row_parser,
    write_experiment,
)
from planner.bench.sim.layouts import LayoutJob, format_table, run_job, write_csv

JOB_LIMIT_S = 1800.0  # lab's wall-clock backstop per layout [s]


def build_experiment(
    seeds: Sequence[int],
    path: Path,
    results: Path,
    environment: Environment,
    concurrency: str = "parallel",
) -> Experiment:
    """A lab experiment at ``path``, one run per layout seed; ``summarize`` writes into
    ``results``."""
    exp = Experiment(path=str(path), environment=environment)
    exp.add_parser(row_parser())
    for seed in seeds:
        run = exp.add_run()
        cmd = [sys.executable, "-m", "planner.bench.sim.layouts_lab", "job", str(seed), concurrency]
        run.add_command("job", cmd, wall_time_limit=JOB_LIMIT_S)
        name_run(run, "layouts", "layouts", f"layout-{seed}")
    add_steps(exp, summarize, Path(exp.eval_dir), results)
    return exp


def summarize(eval_dir: Path, results: Path) -> None:
    props = json.loads((eval_dir / "properties").read_text(encoding="utf-8"))
    names = LayoutJob.__dataclass_fields__
    jobs = sorted(
        (
            LayoutJob(**{k: v for k, v in p.items() if k in names})
            for p in props.values()
            if "ok" in p
        ),
        key=lambda j: j.seed,
    )
    write_csv(jobs, results / "layouts.csv")
    (results / "summary.txt").write_text(format_table(jobs) + "\n", encoding="utf-8")


def job(argv: Sequence[str]) -> int:
    """``SEED [CONCURRENCY]``: one layout job in the current folder -> row.json."""
    row = run_job(int(argv[0]), str(Path.cwd()), *argv[1:2])
    Path(ROW).write_text(json.dumps(asdict(row)) + "\n", encoding="utf-8")
    return 0


def write_script(out: Path, seeds: Sequence[int], jobs: int, concurrency: str = "parallel") -> Path:
    args = f"{list(seeds)!r}, {PLACES}, {concurrency!r}"
    return write_experiment(out, "bench layouts --lab", "planner.bench.sim.layouts_lab", jobs, args)


if __name__ == "__main__" and sys.argv[1:2] == ["job"]:
    sys.exit(job(sys.argv[2:]))
