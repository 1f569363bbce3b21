"""SIGTERM and Ctrl-C of `skillplan plan` while Fast Downward searches: the planner's child
processes (its own process group) end with skillplan, which exits 143 or 130."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

# a cost-optimal search over six transports with three robots: tens of seconds of search
GOAL = (
    "finished pump on packing table and full rotor box on assembly table and motor housing on "
    "warehouse table and screw box on press table and packing box on warehouse table and "
    "empty rotor box on packing table"
)
ROOT = Path(__file__).parents[3]
CMD = [sys.executable, "-m", "planner.cli.app", "plan", "factory_trio", "--goal", GOAL]
CMD += ["--planner", "fast-downward-opt", "--timeout", "300"]


def _children_once_searching(proc: subprocess.Popen[bytes]) -> list[psutil.Process]:
    """The planner processes skillplan started, once the search binary runs."""
    deadline = time.monotonic() + 120
    me = psutil.Process(proc.pid)
    while time.monotonic() < deadline:
        kids = me.children(recursive=True)
        if any("downward" in " ".join(k.cmdline()) for k in kids if k.is_running()):
            return kids
        if proc.poll() is not None:
            pytest.fail("skillplan plan ended before the search started")
        time.sleep(0.2)
    pytest.fail("the search never started")


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_no_planner_process_survives_a_signal(
    sig: signal.Signals, code: int, tmp_path: Path
) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        CMD, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=tmp_path, env=env
    )
    try:
        kids = _children_once_searching(proc)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    alive = [k for k in kids if k.is_running() and k.status() != psutil.STATUS_ZOMBIE]
    assert alive == []
    assert proc.returncode == code
    assert b"interrupted" in err
