"""One run-options model: checked once, when made, with a message naming the valid values;
the CLI, the Python API, run.json and the console make the same options."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from domain.errors import BadInputError
from planner import RunOptions, open_session
from planner.cli.app import main
from planner.console.models import RunRequest
from planner.errors import PlannerError

BAD = [
    ({"planner": "magic"}, PlannerError, "unknown planner 'magic'; choose one of"),
    ({"backend": "gazebo"}, BadInputError, "unknown backend 'gazebo'; choose one of symbolic, sim"),
    ({"max_replans": -1}, BadInputError, "--max-replans must be >= 0, found -1"),
    ({"concurrency": "chaotic"}, BadInputError, "choose one of parallel, sequential"),
    ({"faults": "gravity@2"}, BadInputError, "unknown fault 'gravity'"),
    ({"colour": "red"}, BadInputError, "unknown run option 'colour'; the run options are"),
]


@pytest.mark.parametrize(("change", "error", "message"), BAD)
def test_bad_options_are_refused_before_the_run_folder_is_made(
    tmp_path: Path, change: dict[str, object], error: type[Exception], message: str
) -> None:
    s = open_session("rotor_press")
    with pytest.raises(error, match=message.replace("(", r"\(")):
        s.run("box1 on press table", run_dir=tmp_path / "run", **change)
    assert not (tmp_path / "run").exists()


def test_the_defaults_are_those_of_skillplan_run() -> None:
    o = RunOptions()
    assert (o.backend, o.planner, o.faults, o.seed) == ("sim", "auto", None, 0)
    assert (o.max_replans, o.concurrency, o.run_dir, o.video) == (3, "parallel", None, None)


def test_paths_given_as_text_become_paths() -> None:
    o = RunOptions(backend="symbolic").changed(run_dir="runs/x", video="v.mp4")
    assert o.run_dir == Path("runs/x") and o.video == Path("v.mp4")


def test_run_json_records_the_options_a_resume_reads_back(capsys, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    argv = ["run", "rotor_press", "--goal", "box1 on press table", "--backend", "symbolic"]
    argv += ["--seed", "4", "--max-replans", "2", "--concurrency", "sequential"]
    argv += ["--faults", "grasp_slip@2", "--run-dir", str(tmp_path / "run"), "--json"]
    assert main(argv) == 0
    capsys.readouterr()
    meta = json.loads((tmp_path / "run" / "run.json").read_text())
    expected = RunOptions("symbolic", "auto", "grasp_slip@2", 4, 2, "sequential")
    assert RunOptions.from_json(meta) == expected
    assert {k: meta[k] for k in expected.to_json()} == expected.to_json()


def test_a_run_json_from_before_concurrency_resumes_sequentially() -> None:
    assert RunOptions.from_json({"backend": "symbolic"}).concurrency == "sequential"


def test_the_consoles_request_makes_the_same_options_with_parallel_dispatch() -> None:
    body = RunRequest(scenario="rotor_press", goal="box1 on press table", faults="grasp_slip@2")
    assert body.options() == RunOptions(backend="symbolic", faults="grasp_slip@2")


def test_the_consoles_request_refuses_bad_faults_as_the_cli_does() -> None:
    body = RunRequest(scenario="rotor_press", goal="box1 on press table", faults="gremlins@2")
    with pytest.raises(BadInputError, match="unknown fault 'gremlins'"):
        body.options()
