"""Every exported domain and problem (`skillplan export-pddl` over the scenario catalogue, and
`skillplan bench export` suites of every family) is read by the strict ``pddl`` and ``tarski``
parsers, and the catalogue's problems are solved by the Fast Downward driver and the pyperplan
command (both off the exported files)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from pddl import parse_domain, parse_problem
from tarski.io import PDDLReader

from planner.bench.planning.jobs import FD_DRIVER, FD_UNSOLVABLE, PYPERPLAN
from planner.bench.planning.suite import export_suite
from planner.bench.planning.validate import validate
from planner.cli.app import main
from scenarios.catalogue import CATALOGUE, Case
from scenarios.families import FAMILIES, Size


def read_strictly(domain: Path, problem: Path) -> None:
    """Both parsers read both files (each raises on anything it refuses)."""
    parse_domain(domain)
    parse_problem(problem)
    reader = PDDLReader(raise_on_error=True)
    reader.parse_domain(str(domain))
    reader.parse_instance(str(problem))


def _export(case: Case, out: Path) -> tuple[Path, Path]:
    argv = ["export-pddl", case.scenario, "--goal", case.goal, "--out", str(out)]
    assert main([*argv, *(["--robot", case.robot] if case.robot else [])]) == 0
    return out / "domain.pddl", out / "problem.pddl"


@pytest.mark.parametrize("case", CATALOGUE, ids=lambda c: f"{c.scenario}:{c.goal}:{c.robot}")
def test_catalogue_exports_read_strictly(case: Case, tmp_path: Path) -> None:
    read_strictly(*_export(case, tmp_path))


def test_suites_of_every_family_read_strictly(tmp_path: Path) -> None:
    suite = export_suite(list(FAMILIES), [Size(3, 5, 2)], 1, tmp_path, unsolvable=True)
    for p in suite.problems:
        read_strictly(suite.path(p.domain), suite.path(p.file))


SOLVED = [c for c in CATALOGUE if " and " in c.goal or not c.solvable]


@pytest.mark.parametrize("case", SOLVED, ids=lambda c: f"{c.scenario}:{c.goal}:{c.robot}")
def test_exports_are_solved_by_the_fd_driver_and_the_pyperplan_command(
    case: Case, tmp_path: Path
) -> None:
    domain, problem = _export(case, tmp_path)
    fd = [sys.executable, str(FD_DRIVER), "--alias", "lama-first", "domain.pddl", "problem.pddl"]
    done = subprocess.run(fd, cwd=tmp_path, capture_output=True, timeout=120, check=False)
    pp = [str(PYPERPLAN), "-H", "hff", "-s", "gbf", "domain.pddl", "problem.pddl"]
    subprocess.run(pp, cwd=tmp_path, capture_output=True, timeout=120, check=False)
    if not case.solvable:
        assert done.returncode in FD_UNSOLVABLE
        assert not (tmp_path / "problem.pddl.soln").exists()
        return
    assert done.returncode == 0, done.stdout.decode()[-500:]
    assert validate(domain, problem, (tmp_path / "sas_plan").read_text())
    assert validate(domain, problem, (tmp_path / "problem.pddl.soln").read_text())
