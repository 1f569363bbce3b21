"""Concurrent dispatch: robots overlap, runs are deterministic, a failure of one robot while the
other is busy is recovered for both, and a run killed with two steps in flight resumes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from domain.goals.parse import parse_goal
from domain.store.world_store import WorldStore
from planner.execution.executor import Executor, RunResult
from planner.execution.session import SKILL_PROFILES, open_session
from skills.faults import parse_faults
from skills.symbolic import SymbolicBackend

GOAL = "finished pump on packing table and full rotor box on assembly table"


def _run(concurrency: str, faults: str | None = None, seed: int = 0) -> RunResult:
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    backend = SymbolicBackend(
        session.world.copy(), SKILL_PROFILES, parse_faults(faults, seed), seed
    )
    ex = Executor(session.world, backend, SKILL_PROFILES, concurrency=concurrency, seed=seed)  # type: ignore[arg-type]
    return ex.run(goal)


def _timeline(run: RunResult) -> list[tuple[str, str, float | None, float | None]]:
    return [(s.result.call.skill, str(s.result.call), s.start_s, s.end_s) for s in run.steps]


def test_parallel_overlaps_and_is_faster_than_sequential() -> None:
    par, seq = _run("parallel"), _run("sequential")
    assert par.ok and seq.ok
    robots = {s.result.call.binding["robot"]: s for s in par.steps}
    assert len(robots) == 2
    spans = {
        r: (
            min(s.start_s for s in par.steps if s.result.call.binding["robot"] == r),
            max(s.end_s for s in par.steps if s.result.call.binding["robot"] == r),
        )
        for r in robots
    }
    (a0, a1), (b0, b1) = spans.values()
    assert a0 < b1 and b0 < a1  # the two robots work at the same time
    assert seq.makespan_s >= 1.4 * par.makespan_s


def test_parallel_runs_are_deterministic_for_a_seed() -> None:
    assert _timeline(_run("parallel", "grasp_slip@pick", 3)) == _timeline(
        _run("parallel", "grasp_slip@pick", 3)
    )


def test_a_failure_of_one_robot_while_the_other_is_busy_is_replanned_for_both() -> None:
    run = _run("parallel", "grasp_slip@pick")
    assert run.ok and run.replans >= 1, run.message
    failed = next(s for s in run.steps if not s.result.ok)
    busy = [
        s
        for s in run.steps
        if s.result.call.binding["robot"] != failed.result.call.binding["robot"]
        and s.start_s is not None
        and s.start_s < failed.end_s < s.end_s  # type: ignore[operator]
    ]
    assert busy and all(s.result.ok for s in busy)  # the other robot finished its step
    assert busy[0].index > failed.index  # and committed it after the failure


CHILD = """
import os, signal, sys
from planner.execution import executor
from planner.cli.app import main
calls = []
real = executor.Executor.commit_step
def commit_step(self, *a, **kw):
    calls.append(1)
    if len(calls) == 2:  # the first drive done, the second ending, a pick running
        os.kill(os.getpid(), signal.SIGKILL)
    return real(self, *a, **kw)
executor.Executor.commit_step = commit_step
sys.exit(main(sys.argv[1:]))
"""


def test_kill_9_with_two_steps_in_flight_then_resume(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    args = [
        "run",
        "factory_small",
        "--goal",
        GOAL,
        "--backend",
        "symbolic",
        "--run-dir",
        str(run_dir),
    ]
    child = subprocess.run([sys.executable, "-c", CHILD, *args], capture_output=True, timeout=120)
    assert child.returncode == -9
    events = [json.loads(line) for line in (run_dir / "trace.jsonl").read_text().splitlines()]
    started = sum(e["event"] == "step_start" for e in events)
    ended = sum(e["event"] == "step_end" for e in events)
    assert started - ended >= 2  # two steps were in flight
    resume = subprocess.run(
        [sys.executable, "-c", CHILD.replace("== 2", "== -1"), "run", "--resume", str(run_dir)],
        capture_output=True,
        timeout=120,
        env={**os.environ},
    )
    assert resume.returncode == 0, resume.stderr.decode()
    with WorldStore.open(run_dir / "world.sqlite") as store:
        steps = [row.step for row in store.journal()]
        world = store.world()
    assert steps == list(range(1, len(steps) + 1))
    assert sorted(world.objects) == [f"box{k}" for k in range(1, 7)]
    assert world.object("box5").location.surface == "packing_table"  # type: ignore[union-attr]
    assert world.object("box1").location.surface == "assembly_table"  # type: ignore[union-attr]
    text = (run_dir / "trace.jsonl").read_text()
    assert '"in_flight"' in text  # the resume names the steps that were in flight


class _Stop(Exception):
    """A stop request, raised by the progress callback as the console's is."""


def test_a_stop_request_lets_the_running_steps_finish_and_commit() -> None:
    session = open_session("factory_small")
    goal = parse_goal(GOAL, session.world)
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, parse_faults(None, 0), 0)
    announced: list[str] = []

    def progress(k: int, n: int, call: object, elapsed: float) -> None:
        if len(announced) == 3:
            raise _Stop
        announced.append(str(call))

    ex = Executor(session.world, backend, SKILL_PROFILES, progress=progress, concurrency="parallel")
    try:
        ex.run(goal)
    except _Stop:
        pass
    else:
        raise AssertionError("the stop request did not reach the caller")
    # every step that started finished and committed (in the order they ended); none after
    assert sorted(str(s.result.call) for s in ex.steps) == sorted(announced)
    assert len({s.result.call.binding["robot"] for s in ex.steps}) == 2  # both were busy


def test_a_staged_drive_leaves_early_and_enters_after_the_other_robot_left() -> None:
    run = _run("parallel")
    plan = run.plans[0]
    assert plan.schedule is not None
    staged = [s for s in plan.schedule.steps if s.staged]
    assert staged, "the goal has a drive into a station the other robot holds"
    for s in staged:
        step = run.steps[[x.result.call for x in run.steps].index(s.call)]
        for i in s.released_by:
            other = run.steps[[x.result.call for x in run.steps].index(plan.calls[i])]
            assert s.entry_s is not None and step.start_s < s.entry_s  # it set off early
            assert step.start_s < other.start_s + s.lag_s(i)  # before the other one had left
            assert step.end_s >= other.start_s + s.lag_s(i)  # and entered after
        assert all(c.ok for c in step.result.preconditions)  # checked when it entered
    assert run.makespan_s == pytest.approx(plan.schedule.makespan_s)


def test_a_staged_drive_whose_releaser_never_leaves_fails_and_is_replanned() -> None:
    run = _run("parallel", "drive_blocked@6")  # the Little Helper's drive out of assembly
    assert run.ok, run.message
    blocked, waited = (s for s in run.steps if not s.result.ok)
    assert blocked.result.call.binding["robot"] == "little_helper"
    assert waited.result.call.binding["robot"] == "pr2"
    assert waited.result.failed_step == "wait for the station"
    assert not waited.result.preconditions  # its skill never ran: the PR2 stayed off the station
    assert run.replans == 1
