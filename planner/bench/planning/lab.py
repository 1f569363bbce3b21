"""The Downward Lab experiment behind `skillplan bench lab SUITE_DIR --out DIR`: the same (problem, planner) jobs as `bench run`, as a
Downward Lab experiment (the ``lab`` package).

The command writes ``DIR/experiment.py``, a lab experiment script whose only machine-specific line
is ``ENVIRONMENT = LocalEnvironment(...)``, and runs its steps ``build start parse fetch
summarize`` locally. Each lab run is one job: ``python -m planner.bench.planning.lab job SUITE PROBLEM
PLANNER TIMEOUT MEMORY`` runs :func:`planner.bench.planning.harness.run_job` in the run folder (the same
limits, status rules and plan validation as `bench run`) and writes ``row.json``; a lab parser
turns that into the run's properties; ``summarize`` writes results.csv, results.json,
summary.txt and the plots into DIR from the fetched properties. On a Slurm cluster, replace the
ENVIRONMENT line by a ``SlurmEnvironment`` subclass (see docs/benchmarks.md, "Downward Lab").
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from lab.environments import Environment
from lab.experiment import Experiment
from lab.parser import Parser

from planner.bench.planning.harness import Row, run_job
from planner.bench.planning.jobs import Job
from planner.bench.planning.plots import write_plots
from planner.bench.planning.report import auto_vs_best, summary, write_results
from planner.bench.planning.suite import load_suite

STEPS = ("build", "start", "parse", "fetch", "summarize")
ROW = "row.json"
LAB_SLACK_S = 120.0  # lab's own wall-clock limit is the job's limit plus this backstop [s]

SCRIPT = '''#! /usr/bin/env python
"""Downward Lab experiment written by `skillplan {command}`. Run steps with
`python experiment.py build start parse fetch summarize` (or --all). On a Slurm cluster, replace
ENVIRONMENT by a SlurmEnvironment subclass and run the same steps; see skillplan's docs/benchmarks.md."""

from pathlib import Path

from lab.environments import LocalEnvironment

from {module} import build_experiment

ENVIRONMENT = LocalEnvironment(processes={jobs!r})

HERE = Path(__file__).resolve().parent
exp = build_experiment({args})
exp.run_steps()
'''


PLACES = 'HERE / "exp", HERE, ENVIRONMENT'  # build_experiment's path, results, environment


def write_experiment(out: Path, command: str, module: str, jobs: int, args: str) -> Path:
    """``out/experiment.py``: the Downward Lab experiment that ``skillplan {command}`` writes,
    calling ``module``'s ``build_experiment(args)`` (``args``: its arguments as Python text, the
    names ``HERE``, the script's folder, and ``ENVIRONMENT`` in scope) on ``jobs`` processes."""
    script = out.resolve() / "experiment.py"
    text = SCRIPT.format(command=command, module=module, jobs=jobs, args=args)
    script.write_text(text, encoding="utf-8")
    return script


def build_experiment(
    suite_dir: Path,
    planners: Sequence[str],
    timeout_s: float,
    memory_mb: int,
    path: Path,
    results: Path,
    environment: Environment,
) -> Experiment:
    """A lab experiment at ``path`` with one run per (problem, planner) of the suite; the
    ``summarize`` step writes the result files into ``results``."""
    suite = load_suite(suite_dir)
    exp = Experiment(path=str(path), environment=environment)
    exp.add_parser(row_parser())
    for problem in suite.problems:
        for name in planners:
            run = exp.add_run()
            cmd = [sys.executable, "-m", "planner.bench.planning.lab", "job", str(suite_dir.resolve()),
                   problem.id, name, f"{timeout_s:g}", str(memory_mb)]  # fmt: skip
            run.add_command("job", cmd, wall_time_limit=timeout_s + LAB_SLACK_S)
            name_run(run, name, problem.family, problem.id)
    add_steps(exp, summarize, Path(exp.eval_dir), results, planners, timeout_s)
    return exp


def name_run(run: Any, algorithm: str, domain: str, problem: str) -> None:
    """The properties lab's reports key a run by."""
    run.set_property("id", [algorithm, domain, problem])
    run.set_property("algorithm", algorithm)
    run.set_property("domain", domain)
    run.set_property("problem", problem)


def add_steps(exp: Experiment, summarize: Callable[..., None], *args: Any) -> None:
    """The experiment's steps (:data:`STEPS`): build, start, parse, fetch, then
    ``summarize(*args)``."""
    exp.add_step("build", exp.build)
    exp.add_step("start", exp.start_runs)
    exp.add_step("parse", exp.parse)
    exp.add_fetcher(name="fetch", merge=False)
    exp.add_step("summarize", summarize, *args)


def _read_row(content: str, props: Any) -> None:
    props.update(json.loads(content))


def row_parser() -> Parser:
    parser = Parser()
    parser.add_function(_read_row, file=ROW)
    return parser


def summarize(eval_dir: Path, results: Path, planners: Sequence[str], timeout_s: float) -> None:
    """results.csv/json, summary.txt and the plots from the fetched lab properties."""
    order = {name: k for k, name in enumerate(planners)}
    props = json.loads((eval_dir / "properties").read_text(encoding="utf-8"))
    names = Row.__dataclass_fields__
    rows = sorted(
        (
            Row(**{k: v for k, v in p.items() if k in names})
            for p in props.values()
            if "status" in p
        ),
        key=lambda r: (r.problem, order.get(r.planner, len(order))),
    )
    meta = {"lab_experiment": str(eval_dir), "planners": list(planners), "timeout_s": timeout_s}
    write_results(rows, results, meta)
    text = summary(rows) + "\n\n" + auto_vs_best(rows) + "\n"
    (results / "summary.txt").write_text(text, encoding="utf-8")
    write_plots(rows, results, timeout_s)


def job(argv: Sequence[str]) -> int:
    """``SUITE PROBLEM PLANNER TIMEOUT MEMORY``: one job in the current folder -> row.json."""
    suite_dir, problem_id, planner, timeout, memory = argv
    suite = load_suite(Path(suite_dir))
    problem = next(p for p in suite.problems if p.id == problem_id)
    row = run_job(Job(suite, problem, planner, Path.cwd() / "job", float(timeout)), int(memory))
    Path(ROW).write_text(json.dumps(row.to_json()) + "\n", encoding="utf-8")
    return 0


def write_script(
    out: Path, suite: Path, planners: Sequence[str], jobs: int, timeout_s: float, memory_mb: int
) -> Path:
    """``out/experiment.py``: the experiment for ``suite`` (absolute paths, so it runs anywhere)."""
    at = str(suite.resolve())
    args = f"Path({at!r}), {tuple(planners)!r}, {timeout_s!r}, {memory_mb!r}, {PLACES}"
    return write_experiment(out, "bench lab", "planner.bench.planning.lab", jobs, args)


def run_steps(script: Path) -> int:
    """Run the experiment's steps locally in its folder; lab's exit code (its logs on stderr)."""
    steps = [sys.executable, str(script), *STEPS]
    return subprocess.run(steps, cwd=script.parent, stdout=2, check=False).returncode


if __name__ == "__main__" and sys.argv[1:2] == ["job"]:
    sys.exit(job(sys.argv[2:]))
