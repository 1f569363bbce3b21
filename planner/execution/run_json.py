"""A run's result as JSON: the object `skillplan run --json` prints, `result.json` keeps and the
console serves (:meth:`RunResult.to_json` with the run folder set)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from planner.execution.executor import RunResult


def result_json(result: RunResult, run_dir: Path) -> dict[str, object]:
    return replace(result, run_dir=run_dir).to_json()
