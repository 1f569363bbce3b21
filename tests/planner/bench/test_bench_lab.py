"""`skillplan bench lab`: the suite's jobs as a Downward Lab experiment, run locally."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planner.bench.planning.suite import export_suite
from planner.cli.app import main
from scenarios.families import Size


def test_local_lab_run_gives_the_same_rows_as_bench_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Relative paths throughout, run from the folder that holds them."""
    monkeypatch.chdir(tmp_path)
    export_suite(["logistics"], [Size(3, 5, 2)], 1, Path("suite"), unsolvable=True)
    common = ["suite", "--planners", "pyperplan,auto", "--jobs", "1", "--timeout", "30"]
    assert main(["bench", "run", *common, "--out", "run"]) == 0
    assert main(["bench", "lab", *common, "--out", "lab"]) == 0

    def rows(folder: str) -> list[tuple[object, ...]]:
        data = json.loads((tmp_path / folder / "results.json").read_text())["rows"]
        keys = ("problem", "planner", "status", "valid", "plan_length")
        return sorted(tuple(r[k] for k in keys) for r in data)

    ran = rows("run")
    assert len(ran) == 4 and {r[2] for r in ran} == {"solved", "unsolvable"}
    assert rows("lab") == ran
    assert (
        "ENVIRONMENT = LocalEnvironment(processes=1)"
        in (tmp_path / "lab/experiment.py").read_text()
    )
    assert (tmp_path / "lab/coverage.png").is_file()
    assert (tmp_path / "lab/exp-eval/properties").is_file()
    assert "pyperplan" in capsys.readouterr().out


def test_lab_refuses_a_folder_that_is_not_a_suite(tmp_path: Path) -> None:
    assert main(["bench", "lab", str(tmp_path), "--out", str(tmp_path / "lab")]) == 2


@pytest.mark.parametrize("limit", [["--timeout", "0"], ["--memory", "-1"], ["--jobs", "0"]])
def test_lab_refuses_limits_that_are_not_positive(
    tmp_path: Path, limit: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "lab"
    assert main(["bench", "lab", str(tmp_path), "--out", str(out), *limit]) == 2
    assert "each must be positive" in capsys.readouterr().err and not out.exists()
