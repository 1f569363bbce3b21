"""Execution with monitoring and replanning on the symbolic backend, faults injected by name."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from domain.goals.parse import parse_goal
from planner.cli.app import main
from planner.execution.executor import Executor, RunStatus
from planner.execution.session import SKILL_PROFILES
from planner.execution.trace import Trace
from skills.faults import parse_faults
from skills.symbolic import SymbolicBackend


def _run(session, goal_text, faults=None, max_replans=3):
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, parse_faults(faults))
    trace = Trace(None)
    executor = Executor(
        session.world, backend, SKILL_PROFILES, session.robots, max_replans=max_replans, trace=trace
    )
    return executor.run(parse_goal(goal_text, session.world)), trace, backend


def test_reaches_the_goal_without_faults(rotor):
    result, trace, _ = _run(rotor, "box1 on press table")
    assert result.status is RunStatus.SUCCEEDED and result.replans == 0
    assert [e["event"] for e in trace.events].count("step") == 6


def test_grasp_slip_is_seen_by_the_postcondition_and_replanned(rotor):
    result, trace, backend = _run(rotor, "box1 on press table", "grasp_slip@2")
    assert result.ok and result.replans == 1
    failed = [s for s in result.steps if not s.result.ok]
    assert next(c.name for c in failed[0].result.failed_conditions) == "object in gripper"
    events = [e["event"] for e in trace.events]
    assert "fault" in events and "replan" in events
    assert backend.truth.object("box1").location.surface == "rotor_press_table"


def test_object_displaced_before_the_pick_is_redetected(rotor):
    before = tuple(rotor.world.object("box1").location.local.position[:2])
    result, trace, _ = _run(rotor, "box1 on press table", "object_displaced@pick")
    assert result.ok
    assert any(e["event"] == "fault" for e in trace.events)
    assert tuple(rotor.world.object("box1").location.local.position[:2]) != before


def test_the_budget_ends_a_run_that_keeps_failing(rotor):
    result, _, _ = _run(rotor, "box1 on press table", "grasp_slip@1,grasp_slip@3", max_replans=1)
    assert result.status is RunStatus.FAILED
    assert "gave up after 1 replan;" in result.message and result.replans == 1
    assert result.unmet == ("on(box1, rotor_press_table)",)


def test_world_model_tracks_the_truth_after_a_run(rotor):
    result, _, backend = _run(rotor, "all boxes on press table", "grasp_slip@2")
    assert result.ok
    assert rotor.world.objects == backend.truth.objects


SLIPS = "grasp_slip@1,grasp_slip@4,grasp_slip@7,grasp_slip@10,grasp_slip@13"  # every pick slips


@pytest.mark.parametrize("budget", [0, 1, 2])
def test_replans_and_the_message_agree_with_the_trace(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], budget: int
) -> None:
    run_dir = tmp_path / "run"
    args = ["run", "rotor_press", "--goal", "box1 on press table", "--backend", "symbolic"]
    opts = ["--faults", SLIPS, "--max-replans", str(budget), "--run-dir", str(run_dir)]
    assert main([*args, *opts, "--json"]) == 3
    out = json.loads(capsys.readouterr().out)
    traced = [json.loads(x)["event"] for x in (run_dir / "trace.jsonl").read_text().splitlines()]
    assert out["status"] == "failed"
    assert out["replans"] == budget == traced.count("replan")
    said = "gave up at the first failure" if budget == 0 else f"gave up after {budget} replan"
    assert out["message"].startswith(said)
