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
        "makespan_s": round(result.makespan_s, 3),
        "robot_contacts": result.robot_contacts,
        "steps": [
            {
                "index": s.index,
                "attempt": s.attempt,
                "robot": s.result.call.binding.get("robot"),
                "start_s": None if s.start_s is None else round(s.start_s, 3),
                "end_s": None if s.end_s is None else round(s.end_s, 3),
                **s.result.to_json(),
            }
            for s in result.steps
        ],
        "run_dir": str(run_dir),
    }
