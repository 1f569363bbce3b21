"""`skillplan bench export`: IPC-style suites, byte-identical for the same arguments, refused
into a non-empty folder, and solved by the Fast Downward driver and the pyperplan command."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from planner.bench.planning.jobs import FD_DRIVER, PYPERPLAN
from planner.bench.planning.suite import export_suite, load_suite
from planner.bench.planning.validate import validate
from planner.cli.app import main
from scenarios.families import Size

ARGS = ["bench", "export", "logistics,multi-robot", "--sizes", "3x5x2,4x6x2", "--seed", "2"]


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_same_arguments_give_byte_identical_files(tmp_path: Path) -> None:
    assert main([*ARGS, "--unsolvable", "--out", str(tmp_path / "a")]) == 0
    assert main([*ARGS, "--unsolvable", "--out", str(tmp_path / "b")]) == 0
    a, b = _files(tmp_path / "a"), _files(tmp_path / "b")
    assert a == b
    assert sorted(a) == [
        "domain-drive_empty-platform.pddl",
        "domain-drive_empty-platform_and_drive_holding.pddl",
        "manifest.json",
        *(f"p{k:02d}.pddl" for k in range(1, 9)),
    ]


def test_manifest_names_each_problems_domain_and_parameters(tmp_path: Path) -> None:
    export_suite(["logistics", "pr2"], [Size(3, 5, 2)], 4, tmp_path, unsolvable=True)
    suite = load_suite(tmp_path)
    assert [(p.family, p.solvable) for p in suite.problems] == [
        ("logistics", True), ("logistics", False), ("pr2", True), ("pr2", False),
    ]  # fmt: skip
    assert {p.domain for p in suite.problems} == {
        "domain-drive_empty-platform.pddl",
        "domain-drive_holding.pddl",
    }
    first = suite.problems[0]
    assert (first.size, first.seed, first.unsolvable) == ("3x5x2", 4, False)
    assert first.robots == ("little_helper",) and suite.problems[2].robots == ("pr2",)
    assert first.instance().goal == first.goal  # the parameters rebuild the problem


def test_refuses_a_non_empty_folder_and_leaves_it_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    assert main([*ARGS, "--out", str(tmp_path)]) == 2
    assert "not an empty folder" in capsys.readouterr().err
    assert _files(tmp_path) == {"notes.txt": b"mine"}


def _solve(cmd: list[str], folder: Path, plan_file: Path) -> str:
    subprocess.run(cmd, cwd=folder, check=True, capture_output=True, timeout=60)
    return plan_file.read_text()


def test_small_problems_are_solved_by_the_fd_driver_and_the_pyperplan_command(
    tmp_path: Path,
) -> None:
    export_suite(["logistics", "multi-robot"], [Size(3, 5, 2)], 1, tmp_path / "suite")
    suite = load_suite(tmp_path / "suite")
    for p in suite.problems:
        domain, problem = suite.path(p.domain), suite.path(p.file)
        work = tmp_path / p.id
        work.mkdir()
        fd = [sys.executable, str(FD_DRIVER), "--alias", "lama-first", str(domain), str(problem)]
        assert validate(domain, problem, _solve(fd, work, work / "sas_plan"))
        (work / "problem.pddl").write_bytes(problem.read_bytes())
        pp = [str(PYPERPLAN), "-H", "hff", "-s", "gbf", str(domain), "problem.pddl"]
        assert validate(domain, problem, _solve(pp, work, work / "problem.pddl.soln"))
    assert json.loads(suite.path("manifest.json").read_text())["seed"] == 1
