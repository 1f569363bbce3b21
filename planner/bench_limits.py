"""Run a command under real resource limits: address space (RLIMIT_AS) and wall-clock time.

The command runs in a new session (its own process group) through a tiny shim,
``python -m planner.bench_limits MB -- CMD ...``, that sets RLIMIT_AS and execs CMD (so no
``preexec_fn`` runs in a threaded parent). Every process CMD starts inherits the limit. Past the
wall-clock limit the whole group is killed (SIGKILL). Peak memory is the child's ``ru_maxrss``
from ``wait4``, which covers the child and the descendants it waited for (max, not sum).

This module imports only the standard library: the shim must start fast and small.
"""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

POLL_S = 0.01  # wait4 polling period [s]
SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@dataclass(frozen=True)
class Outcome:
    """How a limited command ended: exit code (negative: killed by that signal), wall time [s],
    peak resident memory [MB], and whether it was stopped at the wall-clock limit."""

    returncode: int
    wall_s: float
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
    shim = [sys.executable, "-m", "planner.bench_limits", str(memory_mb), "--", *argv]
    full_env = {**os.environ, **SINGLE_THREAD, **(env or {})}
    with open(cwd / "stdout.txt", "wb") as out, open(cwd / "stderr.txt", "wb") as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            shim, cwd=cwd, stdout=out, stderr=err, env=full_env, start_new_session=True
        )
        status, usage, timed_out = _wait(proc.pid, t0 + timeout_s)
        wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    _kill_group(proc.pid)  # stragglers the command left behind
    return Outcome(proc.returncode, wall, usage.ru_maxrss / 1024.0, timed_out)


def _wait(pid: int, deadline: float) -> tuple[int, resource.struct_rusage, bool]:
    while True:
        done, status, usage = os.wait4(pid, os.WNOHANG)
        if done:
            return status, usage, False
        if time.perf_counter() > deadline:
            _kill_group(pid)
            _, status, usage = os.wait4(pid, 0)
            return status, usage, True
        time.sleep(POLL_S)


def _kill_group(pgid: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, signal.SIGKILL)


def main(argv: Sequence[str]) -> None:
    """The shim: ``MB -- CMD ...``: limit the address space to MB and exec CMD."""
    if len(argv) < 3 or argv[1] != "--" or not argv[0].isdigit():
        sys.stderr.write("usage: python -m planner.bench_limits MB -- CMD [ARG ...]\n")
        sys.exit(2)
    limit = int(argv[0]) * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    os.execvp(argv[2], list(argv[2:]))


if __name__ == "__main__":
    main(sys.argv[1:])
