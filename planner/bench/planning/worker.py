"""The benchmark worker of skillplan's own planners (``auto`` and the unified-planning engines).

``python -m planner.bench.planning.worker SUITE_DIR PROBLEM_ID PLANNER`` rebuilds the problem's world and
goal from the manifest's generator parameters, runs :func:`planner.planning.plan` on it (goal text
-> bound plan, as ``skillplan plan`` does) and writes, in the current folder, ``plan.txt`` (the
plan as PDDL action lines over the suite's object names, for the validator) and ``worker.json``:
status, the engine used, and ``time_s``, the in-process planning time [s] (parse + build + solve
+ bind; interpreter start-up and imports excluded). Exit code 0 solved, 11 unsolvable, 1 else.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from domain.goals.parse import parse_goal
from domain.pddl.export import Export
from planner.bench.planning.suite import export_instance, load_suite
from planner.execution.session import ROUTES, SKILL_PROFILES
from planner.planning import PlanResult, PlanStatus, plan

EXIT_CODES = {PlanStatus.SOLVED: 0, PlanStatus.UNSOLVABLE: 11}


def pddl_lines(export: Export, result: PlanResult) -> list[str]:
    """The plan's skill calls as PDDL action lines, "(pick little_helper box_1 table_0 ...)"."""
    lines = []
    for call in result.calls:
        name = call.schema  # actions keep their schema names (objects get other names)
        schema = export.schemas[name]
        args = [export.names.pddl(str(call.binding[p.name])) for p in schema.entity_params]
        lines.append(f"({' '.join([name, *args])})")
    return lines


def work(suite_dir: Path, problem_id: str, planner: str, timeout_s: float) -> int:
    suite = load_suite(suite_dir)
    problem = next(p for p in suite.problems if p.id == problem_id)
    inst = problem.instance()
    t0 = time.perf_counter()
    goal = parse_goal(inst.goal, inst.world)
    result = plan(
        inst.world,
        goal,
        SKILL_PROFILES,
        routes=ROUTES,
        planner=planner,
        robots=inst.acting,
        timeout_s=timeout_s,
    )
    elapsed = time.perf_counter() - t0
    if result.solved:
        lines = pddl_lines(export_instance(inst), result)
        Path("plan.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
    report = {
        "status": result.status.value,
        "engine": result.planner,
        "time_s": elapsed,
        "message": result.message,
    }
    Path("worker.json").write_text(json.dumps(report) + "\n", encoding="utf-8")
    return EXIT_CODES.get(result.status, 1)


def main(argv: Sequence[str]) -> int:
    suite_dir, problem_id, planner, timeout = argv
    return work(Path(suite_dir), problem_id, planner, float(timeout))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
