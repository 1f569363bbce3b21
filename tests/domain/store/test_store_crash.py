"""domain.store.world_store under kill -9: every commit that returned is kept, exactly once, and nothing of
a commit that did not return is visible."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from store_fixtures import moved_world, rotor_world, side_files

from domain.store.world_store import WorldStore

HERE = Path(__file__).parent
ROOT = HERE.parents[2]
CHILD = HERE / "store_crash_child.py"


def _start(path: Path, n: int, mode: str) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(HERE)])}
    return subprocess.Popen(
        [sys.executable, str(CHILD), str(path), str(n), mode],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def _check_consistent(path: Path, at_least: int) -> int:
    """The store holds steps 1..k (k >= at_least), each once, each with its own world."""
    with WorldStore.open(path) as store:
        k = store.last_step()
        rows = store.journal()
        assert k >= at_least
        assert [r.step for r in rows] == list(range(1, k + 1))
        assert [r.args for r in rows] == [{"step": s} for s in range(1, k + 1)]
        assert [r.detail for r in rows] == [{"note": "x" * s} for s in range(1, k + 1)]
        assert store.world() == moved_world(k)
        assert all(store.world(s) == moved_world(s) for s in range(0, k + 1, 5))
    return k


def test_kill_9_never_loses_a_returned_commit_nor_keeps_half_of_one(tmp_path: Path) -> None:
    path = tmp_path / "run.db"
    WorldStore.create(path, rotor_world(), {}).close()
    rng = random.Random(7)
    n, confirmed = 400, 0
    for _ in range(6):
        child = _start(path, n, "steps")
        assert child.stdout is not None
        for _ in range(rng.randint(1, 25)):
            line = child.stdout.readline()
            if not line:
                break
            confirmed = int(line)  # commit() had returned when the child printed this
        time.sleep(rng.random() * 0.05)  # land the kill anywhere, often inside a commit
        child.send_signal(signal.SIGKILL)
        child.communicate()
        assert child.returncode in (-signal.SIGKILL, 0), child.stderr
        confirmed = _check_consistent(path, confirmed)  # the next run resumes from here
    assert 0 < confirmed < n


def test_a_run_resumes_after_a_crash_and_finishes(tmp_path: Path) -> None:
    path = tmp_path / "run.db"
    WorldStore.create(path, rotor_world(), {}).close()
    child = _start(path, 1000, "steps")
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "1"
    child.kill()
    child.communicate()
    done = _start(path, 40, "steps")
    _, err = done.communicate(timeout=120)
    assert done.returncode == 0, err
    assert _check_consistent(path, 40) == 40


def test_open_rolls_back_a_commit_interrupted_by_kill_9(tmp_path: Path) -> None:
    path = tmp_path / "run.db"
    WorldStore.create(path, rotor_world(), {}).close()
    out, err = _start(path, 3, "steps").communicate(timeout=60)
    assert out.split() == ["1", "2", "3"], err
    child = _start(path, 0, "mid-commit")
    out, err = child.communicate(timeout=60)
    assert out.strip() == "in-transaction", err
    assert child.returncode == -signal.SIGKILL
    if side_files(path) != ["run.db-journal"]:
        pytest.fail(f"the kill did not leave a hot journal to recover from: {side_files(path)}")
    assert _check_consistent(path, 3) == 3
    assert side_files(path) == []
