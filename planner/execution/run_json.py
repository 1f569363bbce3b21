"""A run's result as JSON: the object `skillplan run --json` prints, `result.json` keeps and the
console serves."""

from __future__ import annotations

from pathlib import Path

from planner.execution.executor import RunResult


def result_json(result: RunResult, run_dir: Path) -> dict[str, object]:
    return {
        "status": result.status.value,
        "goal": result.goal.literals,
        "reached": list(result.reached),
        "unmet": list(result.unmet),
        "replans": result.replans,
        "message": result.message,
        "time_s": round(result.time_s, 4),
        "steps": [
            {"index": s.index, "attempt": s.attempt, **s.result.to_json()} for s in result.steps
        ],
        "run_dir": str(run_dir),
    }
