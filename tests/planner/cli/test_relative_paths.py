"""Every command that takes a path accepts a relative one, run as a user would from another folder
(a subprocess whose working folder is a temporary one): scenario files, task scripts, run folders,
--resume, --video, -o, --out and bench suites."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

SKILLPLAN = [sys.executable, "-c", "import sys; from planner.cli.app import main; sys.exit(main())"]
EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _skillplan(cwd: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    done = subprocess.run(
        [*SKILLPLAN, *argv], cwd=cwd, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, f"skillplan {' '.join(argv)} in {cwd}:\n{done.stderr}"
    return done


@pytest.fixture
def work(tmp_path: Path) -> Path:
    """A folder with a scenario file (the rotor press, its robot 1 m behind the warehouse station)
    and a task script, as a user would keep them."""
    text = resources.files("scenarios").joinpath("bundled", "rotor_press.toml").read_text()
    assert "start = [0.8, 3.0, 0.0]" in text
    folder = tmp_path / "work"
    (folder / "scen").mkdir(parents=True)
    (folder / "scen" / "near.toml").write_text(text.replace("[0.8, 3.0, 0.0]", "[1.0, 1.0, 0.0]"))
    (folder / "tasks").mkdir()
    shutil.copy(EXAMPLES / "get_box_of_rotor_caps.py", folder / "tasks" / "paper.py")
    (tmp_path / "other").mkdir()
    return folder


def test_planning_runs_and_benchmarks_take_relative_paths(work: Path) -> None:
    goal = "box1 on press table"
    plan = _skillplan(work, "plan", "scen/near.toml", "--goal", goal, "--json")
    assert json.loads(plan.stdout)["status"] == "solved"
    _skillplan(work, "export-pddl", "scen/near.toml", "--goal", goal, "--out", "pddl")
    assert (work / "pddl" / "domain.pddl").is_file() and (work / "pddl" / "problem.pddl").is_file()

    _skillplan(
        work,
        "run",
        "scen/near.toml",
        "--goal",
        goal,
        "--backend",
        "symbolic",
        "--run-dir",
        "runs/r1",
    )
    assert json.loads((work / "runs/r1/result.json").read_text())["status"] == "succeeded"
    resumed = _skillplan(work.parent / "other", "run", "--resume", "../work/runs/r1", "--json")
    assert json.loads(resumed.stdout)["status"] == "succeeded"

    task = [
        "task",
        "scen/near.toml",
        "tasks/paper.py:get_box_of_rotor_caps",
        "--backend",
        "symbolic",
    ]
    _skillplan(work, *task, "--run-dir", "runs/t1")
    assert json.loads((work / "runs/t1/result.json").read_text())["status"] == "succeeded"

    _skillplan(work, "bench", "export", "logistics", "--sizes", "3x5x2", "--out", "suite")
    _skillplan(work, "bench", "run", "suite", "--planners", "pyperplan", "--out", "results")
    rows = json.loads((work / "results" / "results.json").read_text())["rows"]
    assert [(r["problem"], r["status"], r["valid"]) for r in rows] == [("p01", "solved", True)]


@pytest.mark.sim
def test_render_and_video_take_relative_paths(work: Path) -> None:
    _skillplan(work, "render", "scen/near.toml", "-o", "pictures/scene.png")
    assert (work / "pictures/scene.png").read_bytes()[:4] == b"\x89PNG"
    goal = ["--goal", "little helper at warehouse"]
    _skillplan(
        work, "run", "scen/near.toml", *goal, "--run-dir", "runs/v", "--video", "videos/v.mp4"
    )
    assert (work / "videos/v.mp4").stat().st_size > 0
    assert json.loads((work / "runs/v/result.json").read_text())["status"] == "succeeded"
