"""Planner child processes end with skillplan.

unified-planning starts a PDDL planner (Fast Downward's driver, which starts its translator and
search binaries) as a child in a session and process group of its own (``start_new_session``),
and ends it on its own timeout. When skillplan itself is interrupted (SIGINT, or SIGTERM, which
the CLI turns into an exception) while the child runs, :func:`end_child` kills that whole process
group, so no ``downward`` search outlives the command that started it.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import subprocess

log = logging.getLogger(__name__)


def end_child(engine: object) -> None:
    """Kill the process group of ``engine``'s running child process, if it has one (the
    unified-planning PDDL engines keep it in ``_process`` while it runs), and reap it."""
    proc = getattr(engine, "_process", None)
    if not isinstance(proc, subprocess.Popen) or proc.poll() is not None:
        return
    log.info("ending planner process group %d", proc.pid)
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)  # its own group: the pid is the group id
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=5.0)
