"""unified-planning's environment: made when a problem is first built, once for every thread."""

from __future__ import annotations

import subprocess
import sys

BUILD_AT_ONCE = """
import threading
from planner import open_session
from domain.pddl.export import build_problem
from skills.library import planning_schemas

session = open_session("rotor_press")
goal = session.goal("box1 on press table")
made, errors = [], []
start = threading.Barrier(4)

def build():
    start.wait()
    try:
        made.append(build_problem(session.world, goal, planning_schemas()).problem.environment)
    except Exception as e:
        errors.append(repr(e))

threads = [threading.Thread(target=build) for _ in range(4)]
for t in threads:
    t.start()
for t in threads:
    t.join()
print(len({id(e) for e in made}), len(made), errors)
"""


def test_problems_built_at_once_by_threads_share_one_environment() -> None:
    # a fresh interpreter: no environment yet, the four threads ask for it at the same time
    done = subprocess.run(
        [sys.executable, "-c", BUILD_AT_ONCE],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    assert done.stdout.strip().splitlines()[-1] == "1 4 []"
