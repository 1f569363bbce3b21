"""Benchmark plots (matplotlib, Agg backend, PNG).

- ``coverage.png``: cumulative coverage over time: for each planner, how many solvable problems
  it solved (valid plan) within t seconds, t on a log axis.
- ``time_vs_size.png``: planning time [s] over problem size (candidate ground actions, log-log)
  on the solvable problems: solved runs as dots, failed runs as crosses at the time they used.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.ticker import NullFormatter

from planner.bench.planning.harness import Row

DPI = 110


def _planners(rows: Sequence[Row]) -> list[str]:
    return list(dict.fromkeys(r.planner for r in rows))


def coverage_plot(rows: Sequence[Row], path: Path, timeout_s: float) -> None:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    total = len({r.problem for r in rows if r.solvable})
    for name in _planners(rows):
        times = sorted(r.time_s for r in rows if r.planner == name and r.solvable and r.solved)
        xs = [min(times, default=timeout_s), *times, timeout_s]
        ys = [0, *range(1, len(times) + 1), len(times)]
        ax.step(xs, ys, where="post", label=f"{name} ({len(times)}/{total})")
    ax.set_xscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("solvable problems solved")
    ax.set_ylim(0, total + 0.5)
    ax.axhline(total, color="grey", lw=0.5, ls=":")
    ax.set_title("Cumulative coverage over time")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def time_plot(rows: Sequence[Row], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, name in enumerate(_planners(rows)):
        color = f"C{k}"
        mine = sorted(
            (r for r in rows if r.planner == name and r.solvable), key=lambda r: r.ground_size
        )
        ok = [r for r in mine if r.solved]
        bad = [r for r in mine if not r.solved]
        ax.plot([r.ground_size for r in ok], [r.time_s for r in ok], "o-", color=color,
                label=name, ms=4, lw=1)  # fmt: skip
        if bad:
            ax.plot([r.ground_size for r in bad], [r.time_s for r in bad], "x", color=color, ms=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("problem size [candidate ground actions]")
    ax.set_ylabel("time [s]")
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_title("Planning time over size, solvable problems (x: not solved)")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def write_plots(rows: Sequence[Row], out: Path, timeout_s: float) -> list[Path]:
    paths = [out / "coverage.png", out / "time_vs_size.png"]
    coverage_plot(rows, paths[0], timeout_s)
    time_plot(rows, paths[1])
    return paths
