"""`skillplan bench fleet --lab`: the same floors as `bench fleet`, as a Downward Lab experiment
(the ``lab`` package), as `bench lab` runs a planner suite (:mod:`planner.bench.planning.lab`).

The command writes ``OUT/experiment.py``, a lab experiment script whose only machine-specific
line is ``ENVIRONMENT = LocalEnvironment(...)``, and runs its steps ``build start parse fetch
summarize`` locally. Each lab run is one floor (algorithm ``bench-fleet``, domain
``fleet-<robots>x<goals>``, problem ``seed-<seed>``): ``python -m planner.bench.fleet_lab job
ROBOTS GOALS SEED TIMEOUT TEMPORAL_TIMEOUT REPLAN`` measures it as `bench fleet` does
(:func:`planner.bench.fleet.measure`: the fleet model, the FD driver, the temporal engine, the
replan) and writes ``row.json``; a lab parser turns that into the run's properties; ``summarize``
writes results.csv, results.json, fleet.png and summary.txt (the table of `bench fleet`) into
OUT from the fetched properties. On a Slurm cluster, replace the ENVIRONMENT line by a
``SlurmEnvironment`` subclass (see docs/benchmarks.md, "Downward Lab").
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Sequence
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

from lab.environments import Environment
from lab.experiment import Experiment

from planner.bench.fleet import FleetRow, Floor, Settings, format_table, measure, write
from planner.bench.planning.lab import (
    PLACES,
    ROW,
    STEPS,
    add_steps,
    name_run,
    row_parser,
    run_steps,
    write_experiment,
)

ALGORITHM = "bench-fleet"
LAB_SLACK_S = 300.0  # [s] lab's wall-clock limit: the floor's planner limits plus this backstop


def build_experiment(
    floors: Sequence[tuple[int, int, int]],
    timeout_s: float,
    temporal_timeout_s: float,
    replan: bool,
    path: Path,
    results: Path,
    environment: Environment,
) -> Experiment:
    """A lab experiment at ``path`` with one run per floor (robots, goals, seed); the
    ``summarize`` step writes the result files into ``results``."""
    exp = Experiment(path=str(path), environment=environment)
    exp.add_parser(row_parser())
    limit = 2 * timeout_s + temporal_timeout_s + (2 * timeout_s if replan else 0.0)
    for robots, goals, seed in floors:
        run = exp.add_run()
        cmd = [sys.executable, "-m", "planner.bench.fleet_lab", "job", str(robots), str(goals),
               str(seed), f"{timeout_s:g}", f"{temporal_timeout_s:g}", str(int(replan))]  # fmt: skip
        run.add_command("job", cmd, wall_time_limit=limit + LAB_SLACK_S)
        name_run(run, ALGORITHM, f"fleet-{robots}x{goals}", f"seed-{seed}")
    add_steps(exp, summarize, Path(exp.eval_dir), results)
    return exp


def rows_of(props: dict[str, dict[str, Any]]) -> list[FleetRow]:
    """The floors' rows from lab properties (runs that wrote no row are left out), in floor
    order."""
    names = {f.name for f in fields(FleetRow)}
    out = []
    for p in props.values():
        if "makespan_s" in p:
            row: dict[str, Any] = {
                k: math.nan if v is None else v for k, v in p.items() if k in names
            }
            out.append(FleetRow(**row))
    return sorted(out, key=lambda r: (r.robots, r.goals, r.seed))


def summarize(eval_dir: Path, results: Path) -> None:
    """results.csv/json, fleet.png and summary.txt from the fetched lab properties."""
    props = json.loads((eval_dir / "properties").read_text(encoding="utf-8"))
    rows = rows_of(props)
    write(rows, results)
    (results / "summary.txt").write_text(format_table(rows) + "\n", encoding="utf-8")


def job(argv: Sequence[str]) -> int:
    """``ROBOTS GOALS SEED TIMEOUT TEMPORAL_TIMEOUT REPLAN``: one floor -> row.json."""
    robots, goals, seed, timeout, temporal, replan = argv
    settings = Settings(float(timeout), float(temporal), replan == "1")
    row = measure(Floor(int(robots), int(goals), int(seed)), settings)
    data = {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in asdict(row).items()}  # fmt: skip
    Path(ROW).write_text(json.dumps(data) + "\n", encoding="utf-8")
    return 0


def write_script(out: Path, floors: Sequence[Floor], jobs: int, settings: Settings) -> Path:
    """``out/experiment.py``: the experiment for ``floors`` (absolute paths: it runs anywhere)."""
    at = [(f.robots, f.goals, f.seed) for f in floors]
    s = settings
    args = f"{at!r}, {s.timeout_s!r}, {s.temporal_timeout_s!r}, {s.replan!r}, {PLACES}"
    return write_experiment(out, "bench fleet --lab", "planner.bench.fleet_lab", jobs, args)


__all__ = ["STEPS", "build_experiment", "job", "rows_of", "run_steps", "summarize", "write_script"]

if __name__ == "__main__" and sys.argv[1:2] == ["job"]:
    sys.exit(job(sys.argv[2:]))
