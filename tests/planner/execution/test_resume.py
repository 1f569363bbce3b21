"""Crash safety: after kill -9 of a run, `skillplan run --resume RUN_DIR` continues from the
last committed step and reaches the goal; the store never loses or duplicates an object; a
foreign, corrupt or other-version run folder is refused and left as it was."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from domain.store.world_store import WorldStore
from domain.world.entities import OnSurface
from planner.cli.app import main

SKILLPLAN = [sys.executable, "-c", "import sys; from planner.cli.app import main; sys.exit(main())"]


def _steps(run_dir: Path) -> int:
    trace = run_dir / "trace.jsonl"
    return trace.read_text().count('"event": "step"') if trace.exists() else 0


@pytest.mark.sim
def test_kill_9_then_resume_reaches_the_goal(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    child = subprocess.Popen(
        [
            *SKILLPLAN,
            "run",
            "rotor_press",
            "--goal",
            "box1 on press table",
            "--run-dir",
            str(run_dir),
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.time() + 120
    while _steps(run_dir) < 3 and child.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    with WorldStore.open(run_dir / "world.sqlite") as store:
        committed = store.last_step()
    assert 1 <= committed < 6, "the kill should land mid-run"
    assert (
        subprocess.run(
            [*SKILLPLAN, "run", "--resume", str(run_dir)], env=env, capture_output=True, timeout=300
        ).returncode
        == 0
    )
    with WorldStore.open(run_dir / "world.sqlite") as store:
        steps = [row.step for row in store.journal()]
        world = store.world()
    assert steps == list(range(1, len(steps) + 1))  # each step once, none lost
    assert sorted(world.objects) == ["box1", "box2", "box3"]
    loc = world.object("box1").location
    assert isinstance(loc, OnSurface) and loc.surface == "rotor_press_table"
    assert json.loads((run_dir / "result.json").read_text())["status"] == "succeeded"


def _symbolic_run(tmp_path: Path, capsys) -> Path:
    run_dir = tmp_path / "run"
    assert (
        main(
            [
                "run",
                "rotor_press",
                "--goal",
                "box1 on press table",
                "--backend",
                "symbolic",
                "--run-dir",
                str(run_dir),
            ]
        )
        == 0
    )
    capsys.readouterr()
    return run_dir


def _digest(folder: Path) -> dict[str, str]:
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda d: (d / "run.json").write_text("{not json"), "is corrupt"),
        (
            lambda d: (d / "run.json").write_text(
                json.dumps(
                    {
                        "format": "skillplan-run",
                        "version": 99,
                        "scenario": "x",
                        "goal": "y",
                        "backend": "sim",
                    }
                )
            ),
            "another version",
        ),
        (lambda d: (d / "world.sqlite").write_bytes(b"garbage" * 100), "world.sqlite"),
        (lambda d: (d / "run.json").unlink(), "not a skillplan run folder"),
    ],
)
def test_a_bad_run_folder_is_refused_and_left_as_it_was(
    tmp_path: Path, capsys, damage, message
) -> None:
    run_dir = _symbolic_run(tmp_path, capsys)
    damage(run_dir)
    before = _digest(run_dir)
    assert main(["run", "--resume", str(run_dir)]) == 2
    assert message in capsys.readouterr().err
    assert _digest(run_dir) == before


def test_resuming_a_finished_run_has_nothing_left_to_do(tmp_path: Path, capsys) -> None:
    run_dir = _symbolic_run(tmp_path, capsys)
    assert main(["run", "--resume", str(run_dir), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "succeeded" and out["steps"] == []
