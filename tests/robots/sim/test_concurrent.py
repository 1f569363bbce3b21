"""Two robots in one MuJoCo world at once: their steps overlap on the one physics clock, the run
is the same to the last bit for a seed, and no robot touches another."""

from __future__ import annotations

import numpy as np
import pytest

from domain.goals.parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.faults import FaultPlan

pytestmark = pytest.mark.sim

GOAL = "little helper at warehouse and pr2 at assembly station"


def _run(seed: int):  # type: ignore[no-untyped-def]
    session = open_session("factory_small")
    backend = make_backend(
        "sim", session.world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), seed)
    )
    ex = Executor(session.world, backend, SKILL_PROFILES, concurrency="parallel", seed=seed)
    run = ex.run(parse_goal(GOAL, session.world))
    qpos = backend.scene.data.qpos.copy()  # type: ignore[attr-defined]
    backend.close()
    return run, qpos


def test_two_drives_at_once_deterministic_for_a_seed() -> None:
    (a, qa), (b, qb) = _run(1), _run(1)
    assert a.ok and b.ok, (a.message, b.message)
    times = [(s.result.call.binding["robot"], s.start_s, s.end_s) for s in a.steps]
    assert times == [(s.result.call.binding["robot"], s.start_s, s.end_s) for s in b.steps]
    assert np.array_equal(qa, qb)
    (r1, s1, e1), (r2, s2, e2) = times
    assert r1 != r2 and s1 < e2 and s2 < e1  # at the same time
    assert a.makespan_s < (e1 - s1) + (e2 - s2)
    assert a.robot_contacts == 0
