"""Benchmark results as files and tables: results.csv, results.json, the per-planner summary and
``auto`` against the best planner at each size.

Coverage counts the solvable problems a planner solved with a plan the validator accepts; an
unsolvable problem counts as handled when the planner proves it unsolvable. Median time is over
the solved problems [s]; total time sums every job's time [s], failures at what they used.
"""

from __future__ import annotations

import csv
import json
import statistics
from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path

from planner.bench.planning.harness import Row


def write_results(rows: Sequence[Row], out: Path, meta: dict[str, object]) -> None:
    """results.csv (one row per job) and results.json (``meta`` + the rows)."""
    names = [f.name for f in fields(Row)]
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        for r in rows:
            writer.writerow(r.to_json())
    data = {**meta, "rows": [r.to_json() for r in rows]}
    (out / "results.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")


def _planners(rows: Sequence[Row]) -> list[str]:
    return list(dict.fromkeys(r.planner for r in rows))


def summary(rows: Sequence[Row]) -> str:
    """Per planner: coverage, proofs of unsolvability, failures, median and total time."""
    head = (
        f"{'planner':<18} {'coverage':>9} {'unsolv.':>7} {'timeout':>7} {'memout':>6} "
        f"{'crash':>5} {'invalid':>7} {'median [s]':>10} {'total [s]':>9}"
    )
    lines = [head, "-" * len(head)]
    for name in _planners(rows):
        mine = [r for r in rows if r.planner == name]
        solvable = [r for r in mine if r.solvable]
        solved = [r for r in solvable if r.solved]
        proofs = sum(1 for r in mine if not r.solvable and r.status == "unsolvable")
        unsolvable = sum(1 for r in mine if not r.solvable)
        median = statistics.median(r.time_s for r in solved) if solved else float("nan")
        lines.append(
            f"{name:<18} {f'{len(solved)}/{len(solvable)}':>9} "
            f"{f'{proofs}/{unsolvable}':>7} {_count(mine, 'timeout'):>7} "
            f"{_count(mine, 'memout'):>6} {_count(mine, 'crash'):>5} "
            f"{sum(1 for r in mine if r.valid is False):>7} {median:>10.3f} "
            f"{sum(r.time_s for r in mine):>9.2f}"
        )
    return "\n".join(lines)


def _count(rows: Sequence[Row], status: str) -> int:
    return sum(1 for r in rows if r.status == status)


def auto_vs_best(rows: Sequence[Row]) -> str:
    """Per (family, size) of solvable problems: the fastest planner that solved it, and auto's
    engine, time and ratio to the fastest."""
    if "auto" not in _planners(rows):
        return ""
    head = (
        f"{'family':<12} {'size':<9} {'ground':>6} {'best':<18} {'best [s]':>8} "
        f"{'auto engine':<18} {'auto [s]':>8} {'auto/best':>9}"
    )
    lines = [head, "-" * len(head)]
    for key in dict.fromkeys((r.family, r.size, r.problem) for r in rows if r.solvable):
        group = [r for r in rows if (r.family, r.size, r.problem) == key]
        solved = [r for r in group if r.solved]
        auto = next(r for r in group if r.planner == "auto")
        if not solved:
            lines.append(f"{key[0]:<12} {key[1]:<9} {auto.ground_size:>6} (none solved)")
            continue
        best = min(solved, key=lambda r: r.time_s)
        auto_s = f"{auto.time_s:.3f}" if auto.solved else auto.status
        ratio = f"{auto.time_s / best.time_s:.2f}" if auto.solved and best.time_s > 0 else "-"
        lines.append(
            f"{key[0]:<12} {key[1]:<9} {auto.ground_size:>6} {best.planner:<18} "
            f"{best.time_s:>8.3f} {auto.engine:<18} {auto_s:>8} {ratio:>9}"
        )
    return "\n".join(lines)
