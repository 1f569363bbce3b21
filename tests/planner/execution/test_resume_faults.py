"""Resume keeps the truth: a fault is on record (the trace) before it changes the world, and a run
killed after the record is resumed in the world the fault made, not the one the last checkpoint
holds. kill -9 is a real SIGKILL of a real `skillplan run` process."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from domain.goals.parse import parse_goal
from planner.execution.executor import Executor, RunStatus
from planner.execution.resume import lost_disturbances, read_trace
from planner.execution.session import SKILL_PROFILES, Session, resume_run
from planner.execution.trace import Trace
from skills.faults import Disturbance, Spot, parse_faults
from skills.symbolic import SymbolicBackend

RUN = "import sys; from planner.cli.app import main; sys.exit(main())"
# The child dies at a chosen moment: right after it wrote a record of EVENT to its trace (a fault:
# on record, the truth not changed yet, the step it fired at not committed). It hangs there until
# the test kills it with SIGKILL.
HANG_AFTER = """
import sys, threading
from planner.execution.trace import Trace
write = Trace.write
def write_then_hang(self, event, **fields):
    write(self, event, **fields)
    if event == {event!r}:
        threading.Event().wait()
Trace.write = write_then_hang
"""
DEADLINE_S = 600  # only a bound for a broken child; the test waits on the trace, not a clock


def _events(run_dir: Path, event: str) -> list[dict[str, Any]]:
    return [e for e in read_trace(run_dir / "trace.jsonl") if e["event"] == event]


def _faults_on_record(run_dir: Path) -> list[dict[str, Any]]:
    return _events(run_dir, "fault")


def _kill_after_the_fault(args: list[str], run_dir: Path, hang: bool, event: str = "fault") -> None:
    """Start `skillplan run ARGS`, SIGKILL it as soon as a fault is in its trace; ``hang``: it
    stops right after its first record of ``event``."""
    code = (HANG_AFTER.format(event=event) if hang else "") + RUN
    seen = _faults_on_record if event == "fault" else lambda d: _events(d, event)
    child = subprocess.Popen(
        [sys.executable, "-c", code, "run", *args, "--run-dir", str(run_dir)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + DEADLINE_S
    while not seen(run_dir) and child.poll() is None:
        assert time.monotonic() < deadline, "the run never got to its fault"
        time.sleep(0.02)
    with contextlib.suppress(ProcessLookupError):
        os.killpg(child.pid, signal.SIGKILL)
    child.wait()
    assert _faults_on_record(run_dir), "the run ended without its fault"


def _resume(run_dir: Path) -> tuple[int, dict[str, object], str]:
    done = subprocess.run(
        [sys.executable, "-c", RUN, "run", "--resume", str(run_dir), "--json"],
        capture_output=True,
        text=True,
        timeout=DEADLINE_S,
    )
    out = json.loads(done.stdout) if done.stdout.strip() else {}
    return done.returncode, out, done.stderr


ROTOR = ["rotor_press", "--goal", "box1 on press table", "--backend", "symbolic"]
TWO_ROBOTS = [  # two robots at once (parallel dispatch): the other one's step may be in flight
    "factory_small",
    "--goal",
    "box1 on packing table and box5 on warehouse table",
    "--backend",
    "symbolic",
]


@pytest.mark.parametrize(
    ("args", "hang"),
    [(ROTOR, True), (ROTOR, False), (TWO_ROBOTS, True)],
    ids=["killed-before-the-change", "killed-later", "two-robots-killed-before-the-change"],
)
def test_an_object_removed_before_a_kill_stays_gone_after_resume(
    tmp_path: Path, args: list[str], hang: bool
) -> None:
    run_dir = tmp_path / "run"
    _kill_after_the_fault([*args, "--faults", "object_removed@pick"], run_dir, hang)
    (fault,) = _faults_on_record(run_dir)
    assert fault["kind"] == "object_removed" and fault["skill"] == "pick"
    gone = fault["object"]
    code, out, err = _resume(run_dir)
    assert code == 3, err
    assert out["status"] == "unreachable"
    assert f"{gone} not found anywhere" in str(out["message"])
    steps: list[dict[str, Any]] = out["steps"]  # type: ignore[assignment]
    assert not any(s["args"].get("object") == gone and s["outcome"] == "succeeded" for s in steps)
    if hang:  # the change the killed run never made was made by the resume
        reapplied = _events(run_dir, "reapplied")
        assert [e["object"] for e in reapplied] == [gone]
    assert len(_faults_on_record(run_dir)) == 1  # it fired once: the resume did not fire it again


@pytest.mark.sim
def test_in_the_physics_an_object_removed_before_a_kill_stays_gone_after_resume(
    tmp_path: Path,
) -> None:
    run_dir = tmp_path / "run"
    args = ["rotor_press", "--goal", "box1 on press table", "--faults", "object_removed@pick"]
    _kill_after_the_fault([*args, "--perception", "geometric"], run_dir, hang=True)
    code, out, err = _resume(run_dir)
    assert code == 3, err
    assert "box1 not found anywhere" in str(out["message"])
    reapplied = _events(run_dir, "reapplied")
    assert [e["object"] for e in reapplied] == ["box1"]


def test_an_object_moved_before_a_kill_is_found_where_it_was_moved(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    args = ["factory_small", "--goal", "box1 on packing table", "--robot", "little_helper"]
    faults = ["--backend", "symbolic", "--faults", "object_moved@pick"]
    _kill_after_the_fault([*args, *faults], run_dir, hang=True)
    (fault,) = _faults_on_record(run_dir)
    put = fault["put"]
    assert isinstance(put, dict) and put["surface"] not in ("warehouse_table", "packing_table")
    code, out, err = _resume(run_dir)
    assert code == 0, err
    # box1 was not where the belief had it: the resumed run searched and fetched it from there
    steps: list[dict[str, Any]] = out["steps"]  # type: ignore[assignment]
    picks = [
        s["args"]["surface"] for s in steps if s["skill"] == "pick" and s["outcome"] == "succeeded"
    ]
    assert picks and picks[0] == put["surface"]


def test_the_truth_checkpoint_keeps_an_object_moved_where_the_belief_lost_it(
    tmp_path: Path,
) -> None:
    """Killed after the failed pick was committed: the belief has box1 missing from the
    warehouse, the truth (the symbolic backend's checkpoint) has it where the fault put it."""
    run_dir = tmp_path / "run"
    args = ["factory_small", "--goal", "box1 on packing table", "--robot", "little_helper"]
    faults = ["--backend", "symbolic", "--faults", "object_moved@pick"]
    _kill_after_the_fault([*args, *faults], run_dir, hang=True, event="replan")
    (fault,) = _faults_on_record(run_dir)
    code, out, err = _resume(run_dir)
    assert code == 0, err
    assert not _events(run_dir, "reapplied")  # the checkpoint has it: nothing to make again
    steps: list[dict[str, Any]] = out["steps"]  # type: ignore[assignment]
    picks = [
        s["args"]["surface"] for s in steps if s["skill"] == "pick" and s["outcome"] == "succeeded"
    ]
    assert picks and picks[0] == fault["put"]["surface"]


def _fault(kind: str, after_step: int, obj: str = "box1") -> dict[str, object]:
    d = Disturbance(kind, 0, after_step + 1, "pr2", "pick", obj, None, "x")  # type: ignore[arg-type]
    return {"event": "fault", "after_step": after_step, **d.to_json()}


def test_only_lasting_faults_recorded_after_the_checkpoint_are_made_again() -> None:
    events = [
        _fault("object_removed", 1, "box1"),  # in the checkpoint of step 2
        _fault("object_removed", 2, "box2"),
        _fault("grasp_slip", 2, "box3"),  # went with the step in flight
        {"event": "fault", "what": "object_removed: box4 was taken out"},  # an older run folder
        {"event": "step", "after_step": 2},
    ]
    assert [d.object for d in lost_disturbances(events, 2)] == ["box2"]


def test_a_disturbance_reads_back_from_its_trace_record() -> None:
    d = Disturbance("object_moved", 1, 4, "pr2", "pick", "box1", Spot("t2", 0.2, 0.3, 0.1), "moved")
    assert Disturbance.from_json(json.loads(json.dumps(d.to_json()))) == d


class _TruthAtRecord(Trace):
    """A trace that notes, as each fault is written, whether its object is still in the truth."""

    def __init__(self, backend: SymbolicBackend) -> None:
        super().__init__(None)
        self.backend, self.present = backend, []

    def write(self, event: str, **fields: Any) -> None:
        if event == "fault":
            self.present.append(fields["object"] in self.backend.truth.objects)
        super().write(event, **fields)


def test_the_fault_is_on_record_before_the_truth_changes(rotor: Session) -> None:
    faults = parse_faults("object_removed@pick")
    backend = SymbolicBackend(rotor.world.copy(), SKILL_PROFILES, faults)
    trace = _TruthAtRecord(backend)
    ex = Executor(rotor.world, backend, SKILL_PROFILES, rotor.robots, trace=trace)
    result = ex.run(parse_goal("box1 on press table", rotor.world))
    assert result.status is RunStatus.UNREACHABLE
    assert trace.present == [True] and "box1" not in backend.truth.objects
    (fault,) = [e for e in trace.events if e["event"] == "fault"]
    assert fault["after_step"] == 1  # written after the drive was committed, before the pick


class _Stop(Exception):
    pass


def _stop_before(step: int) -> Callable[[int, int, object, float], None]:
    def progress(k: int, n: int, call: object, elapsed_s: float) -> None:
        if k == step:
            raise _Stop

    return progress


def test_a_step_numbered_fault_counts_the_run_s_steps_across_a_resume(
    rotor: Session, tmp_path: Path
) -> None:
    run_dir = tmp_path / "run"
    # drive, pick, place on the platform, drive, pick from the platform (step 5), place
    with pytest.raises(_Stop):
        rotor.run(
            "box1 on press table",
            backend="symbolic",
            faults="grasp_slip@4",
            run_dir=run_dir,
            progress=_stop_before(3),
        )
    result = resume_run(run_dir)
    assert result.ok and result.replans == 1
    (slipped,) = [s for s in result.steps if not s.result.ok]
    assert (slipped.index, slipped.result.call.binding["surface"]) == (5, "platform")
