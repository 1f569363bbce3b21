"""`skillplan bench lab`: the suite's jobs as a Downward Lab experiment, run locally."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planner.bench.planning.suite import export_suite
from planner.cli.app import main
from scenarios.families import Size


def test_local_lab_run_gives_the_same_rows_as_bench_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    export_suite(["logistics"], [Size(3, 5, 2)], 1, tmp_path / "suite", unsolvable=True)
    out = tmp_path / "lab"
    argv = ["bench", "lab", str(tmp_path / "suite"), "--planners", "pyperplan", "--jobs", "1"]
    assert main([*argv, "--timeout", "30", "--out", str(out)]) == 0
    rows = json.loads((out / "results.json").read_text())["rows"]
    assert [(r["problem"], r["planner"], r["status"], r["valid"]) for r in rows] == [
        ("p01", "pyperplan", "solved", True),
        ("p02", "pyperplan", "unsolvable", None),
    ]
    assert "ENVIRONMENT = LocalEnvironment(processes=1)" in (out / "experiment.py").read_text()
    assert (out / "coverage.png").is_file() and (out / "exp-eval" / "properties").is_file()
    assert "pyperplan" in capsys.readouterr().out


def test_lab_refuses_a_folder_that_is_not_a_suite(tmp_path: Path) -> None:
    assert main(["bench", "lab", str(tmp_path), "--out", str(tmp_path / "lab")]) == 2
