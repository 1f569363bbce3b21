"""Run a command under real resource limits: address space (RLIMIT_AS) and wall-clock time.

The command runs in a new session (its own process group) under a tiny shim,
``python -m planner.bench.planning.limits MB -- CMD ...``, that forks CMD with RLIMIT_AS set (so no
``preexec_fn`` runs in the threaded harness) and waits for it. Every process CMD starts inherits
the limit. Past the wall-clock limit the whole group is killed (SIGKILL). Peak memory is CMD's
``ru_maxrss`` from the shim's ``wait4``: the max over CMD and the descendants it waited for (not
the sum), plus the few MB of the shim a forked child starts with (forking the large harness
itself would count the harness). A job killed at its time limit has no peak memory (NaN).

This module imports only the standard library: the shim must start fast and small.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import resource
import signal
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

RUSAGE = "rusage.json"  # the shim's report of the peak memory, in the job folder
POLL_S = 0.01  # wait4 polling period [s]
SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@dataclass(frozen=True)
class Outcome:
    """How a limited command ended: exit code (negative: killed by that signal), wall time [s],
    peak resident memory [MB], and whether it was stopped at the wall-clock limit."""

    returncode: int
    wall_s: float  # [s]
    peak_mb: float
    timed_out: bool


def run_limited(
    argv: Sequence[str],
    cwd: Path,
    timeout_s: float,
    memory_mb: int,
    env: Mapping[str, str] | None = None,
) -> Outcome:
    """Run ``argv`` in ``cwd`` with at most ``memory_mb`` [MB] of address space and
    ``timeout_s`` [s] of wall-clock time; stdout/stderr go to cwd/stdout.txt and stderr.txt."""
    shim = [sys.executable, "-m", "planner.bench.planning.limits", str(memory_mb), "--", *argv]
    full_env = {**os.environ, **SINGLE_THREAD, **(env or {})}
    with open(cwd / "stdout.txt", "wb") as out, open(cwd / "stderr.txt", "wb") as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            shim, cwd=cwd, stdout=out, stderr=err, env=full_env, start_new_session=True
        )
        status, timed_out = _wait(proc.pid, t0 + timeout_s)
        wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    _kill_group(proc.pid)  # stragglers the command left behind
    return Outcome(proc.returncode, wall, _peak_mb(cwd / RUSAGE), timed_out)


def _peak_mb(path: Path) -> float:
    if not path.is_file():
        return math.nan
    return float(json.loads(path.read_text(encoding="utf-8"))["peak_kb"]) / 1024.0


def _wait(pid: int, deadline: float) -> tuple[int, bool]:
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return status, False
        if time.perf_counter() > deadline:
            _kill_group(pid)
            _, status = os.waitpid(pid, 0)
            return status, True
        time.sleep(POLL_S)


def _kill_group(pgid: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, signal.SIGKILL)


def main(argv: Sequence[str]) -> None:
    """The shim: ``MB -- CMD ...``: run CMD with its address space limited to MB, wait for it,
    write its peak memory to ``rusage.json`` and exit with its exit code (128 + N when killed
    by signal N)."""
    if len(argv) < 3 or argv[1] != "--" or not argv[0].isdigit():
        sys.stderr.write("usage: python -m planner.bench.planning.limits MB -- CMD [ARG ...]\n")
        sys.exit(2)
    limit = int(argv[0]) * 1024 * 1024
    pid = os.fork()
    if pid == 0:
        try:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            os.execvp(argv[2], list(argv[2:]))
        finally:
            os._exit(127)
    _, status, usage = os.wait4(pid, 0)
    Path(RUSAGE).write_text(json.dumps({"peak_kb": usage.ru_maxrss}) + "\n", encoding="utf-8")
    code = os.waitstatus_to_exitcode(status)
    os._exit(code if code >= 0 else 128 - code)


if __name__ == "__main__":
    main(sys.argv[1:])
