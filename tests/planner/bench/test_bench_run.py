"""`skillplan bench run`: the validator rejects wrong plans, a tiny run writes CSV, JSON and
plots, and a planner over its time or memory limit, or crashing, is recorded as such."""

from __future__ import annotations

import csv
import json
import math
import sys
import time
from pathlib import Path

import pytest

from planner.bench.planning.harness import run_job
from planner.bench.planning.jobs import Job, RunStatus
from planner.bench.planning.limits import run_limited
from planner.bench.planning.suite import Suite, export_suite, load_suite
from planner.bench.planning.validate import validate
from planner.cli.app import main
from scenarios.families import Size


@pytest.fixture(scope="module")
def suite(tmp_path_factory: pytest.TempPathFactory) -> Suite:
    folder = tmp_path_factory.mktemp("suite")
    export_suite(["logistics"], [Size(3, 5, 2)], 1, folder, unsolvable=True)
    return load_suite(folder)


def _job(suite: Suite, planner: str, tmp: Path, timeout_s: float = 30.0) -> Job:
    return Job(suite, suite.problems[0], planner, tmp / planner, timeout_s)


def test_validator_accepts_the_plan_and_rejects_a_wrong_one(suite: Suite, tmp_path: Path) -> None:
    row = run_job(_job(suite, "pyperplan", tmp_path), memory_mb=2048)
    assert row.solved and row.valid is True
    steps = (tmp_path / "pyperplan" / "problem.pddl.soln").read_text().splitlines()
    domain, problem = suite.path(suite.problems[0].domain), suite.path(suite.problems[0].file)
    assert validate(domain, problem, "\n".join(steps))
    assert not validate(domain, problem, "\n".join(steps[:-1]))  # stops short of the goal
    assert not validate(domain, problem, "\n".join(steps[1:]))  # picks before driving there
    assert not validate(domain, problem, "(fly little_helper station_0)")  # no such action


def test_tiny_run_writes_csv_json_and_plots(
    suite: Suite, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    argv = ["bench", "run", str(suite.folder), "--planners", "pyperplan,auto"]
    assert main([*argv, "--timeout", "30", "--jobs", "2", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "results.csv").read_text().splitlines()))
    assert [(r["problem"], r["planner"], r["status"]) for r in rows] == [
        ("p01", "pyperplan", "solved"), ("p01", "auto", "solved"),
        ("p02", "pyperplan", "unsolvable"), ("p02", "auto", "unsolvable"),
    ]  # fmt: skip
    assert all(r["valid"] == "True" for r in rows if r["status"] == "solved")
    data = json.loads((out / "results.json").read_text())
    assert data["planners"] == ["pyperplan", "auto"] and len(data["rows"]) == 4
    for png in ("coverage.png", "time_vs_size.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
    printed = capsys.readouterr().out
    assert "coverage" in printed and "auto/best" in printed


def test_a_planner_over_its_memory_limit_is_a_memout(suite: Suite, tmp_path: Path) -> None:
    row = run_job(_job(suite, "fast-downward", tmp_path), memory_mb=12)
    assert row.status == RunStatus.MEMOUT.value and row.valid is None


def test_a_planner_over_its_time_limit_is_a_timeout(suite: Suite, tmp_path: Path) -> None:
    row = run_job(_job(suite, "fast-downward-opt", tmp_path, timeout_s=0.05), memory_mb=2048)
    assert row.status == RunStatus.TIMEOUT.value and row.valid is None


def test_a_crashing_planner_is_a_crash(suite: Suite, tmp_path: Path) -> None:
    broken = tmp_path / "broken"
    broken.mkdir()
    for p in suite.folder.iterdir():
        (broken / p.name).write_bytes(p.read_bytes())
    (broken / "p01.pddl").write_text("(define (problem")
    row = run_job(_job(load_suite(broken), "pyperplan", tmp_path), memory_mb=2048)
    assert row.status == RunStatus.CRASH.value


def test_the_timeout_kills_the_whole_process_group(tmp_path: Path) -> None:
    started = tmp_path / "grandchild-pid"
    (tmp_path / "late.py").write_text(
        f"import os, time\nopen({str(started)!r}, 'w').write(str(os.getpid()))\ntime.sleep(60)\n"
    )
    code = (
        "import os, subprocess, sys, time; subprocess.Popen([sys.executable, 'late.py'])\n"
        f"while not os.path.exists({str(started)!r}): time.sleep(0.01)\n"
        "time.sleep(60)"
    )
    outcome = run_limited([sys.executable, "-c", code], tmp_path, 5.0, 2048)
    assert outcome.timed_out and math.isnan(outcome.peak_mb)
    assert started.exists(), "the grandchild should have started before the timeout"
    pid = int(started.read_text())
    for _ in range(100):  # the kill is sent to the group; the grandchild goes with it
        if not _alive(pid):
            break
        time.sleep(0.1)
    assert not _alive(pid), "the grandchild outlived the timeout"


def _alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie, killed but not reaped, does not)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except FileNotFoundError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def test_peak_memory_is_measured(tmp_path: Path) -> None:
    """The peak of a job that touches 200 MiB is the peak of an empty job plus 200 MiB."""
    code = "b = bytearray({} * 1024 * 1024); b[::4096] = b'x' * len(b[::4096])"
    empty = run_limited([sys.executable, "-c", code.format(0)], tmp_path, 30, 2048)
    full = run_limited([sys.executable, "-c", code.format(200)], tmp_path, 30, 2048)
    assert empty.returncode == full.returncode == 0
    assert full.peak_mb - empty.peak_mb == pytest.approx(200, rel=0.05)
