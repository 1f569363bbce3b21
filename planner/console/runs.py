"""Runs in background threads, their events pushed to subscribers, a safe stop.

Each run has a worker thread that builds the backend (in that thread: the sim renderer's GL
context lives there), runs the executor and writes result.json. Everything it reports goes into
the run's ordered list of items, which the events stream replays from any index:

    trace     a trace.jsonl record (plan, step, fault, replan, end), as written
    progress  a step about to start: {"k", "n", "robot", "call", "skill", "args"}
    world     the robots' world model after a plan or step (world_view)
    keyframe  a new camera keyframe of the sim backend: {"index", "name"}
    poses     the robots' base poses while they move: {"t", "robots": {id: [x, y, yaw]}}, read
              from the backend every POSE_S (the sim's physics; the symbolic backend moves a
              robot when its step commits)
    state     {"state", "status"} when the run starts and ends

A stop request is honoured between steps: the step under way finishes and is committed (world
store, journal, trace) before the run ends with status "stopped". One run at a time per
scenario: each run has its own copy of the scenario's world, so a second run on the same floor
would move the same objects in another world (409; orders share one fleet instead).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domain.errors import SkillplanError
from planner.console.adapter import RunSpec, prepare_run, stopped
from planner.console.errors import ConsoleError
from planner.console.fleet import FleetHost
from planner.console.models import RunStateName
from planner.console.world_view import world_view
from planner.execution.run_dir import write_json
from planner.execution.run_json import result_json
from planner.execution.session import PreparedRun, Session
from planner.execution.trace import Trace
from skills.results import SkillCall

log = logging.getLogger(__name__)
Item = tuple[str, dict[str, Any]]
StepGate = Callable[[str, int], None]  # (run id, step k) -> None; may block (tests)
POSE_S = 0.25  # how often a run's robot poses are read while it runs [s] (4 Hz)


class RunStopped(Exception):
    """Raised between steps in the worker when a stop was requested."""


class LiveTrace(Trace):
    """The run's trace.jsonl, each record also pushed to the run's subscribers."""

    def __init__(self, path: Path, run: LiveRun) -> None:
        super().__init__(path)
        self.run = run

    def write(self, event: str, **fields: Any) -> None:
        super().write(event, **fields)
        self.run.on_trace(self.events[-1])


@dataclass
class LiveRun:
    id: str
    run_dir: Path
    scenario: str
    spec: RunSpec
    robots: frozenset[tuple[str, str]]  # (scenario, robot id) pairs it holds
    state: RunStateName = "queued"
    result: dict[str, Any] | None = None
    items: list[Item] = field(default_factory=list)
    stop_requested: threading.Event = field(default_factory=threading.Event)
    job: PreparedRun | None = None
    last_seen: dict[str, float] = field(default_factory=dict)
    view: dict[str, Any] | None = None  # the latest world view, made in the worker thread
    keyframes: int = 0
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def push(self, kind: str, data: dict[str, Any]) -> None:
        with self._lock:
            self.items.append((kind, data))

    def finish(self, data: dict[str, Any]) -> None:
        """Push the last item (the final state) and mark the run done, at once: a stream that
        sees "done" has every item, and no item comes after the last."""
        with self._lock:
            self.items.append(("state", data))
            self.state = "done"

    def since(self, index: int) -> tuple[list[Item], bool]:
        """The items from ``index`` on, and whether the run was done before they were read."""
        done = self.state == "done"
        with self._lock:
            return self.items[index:], done

    def on_trace(self, record: dict[str, Any]) -> None:
        self.push("trace", record)
        if record["event"] == "step":
            for value in record.get("args", {}).values():
                self.last_seen[str(value)] = record["time"]
        if record["event"] in ("plan", "step", "end") and self.job is not None:
            self.view = world_view(self.job.world, self.last_seen)
            self.push("world", self.view)
        self._new_keyframes()

    def steps(self) -> list[dict[str, Any]]:
        """The steps committed so far (the `run --json` step objects)."""
        job = self.job
        return [step.to_json() for step in list(job.steps)] if job is not None else []

    def watch_poses(self) -> None:
        """Push the robots' base poses every POSE_S while the run goes on, when they moved
        (run in a thread of its own; reads the backend's base joints, nothing else)."""
        last: dict[str, list[float]] = {}
        while self.state != "done":
            time.sleep(POSE_S)
            poses = self._poses()
            if poses and poses != last:
                last = poses
                item = {"t": self._clock(), "robots": poses}
                with self._lock:  # none after the run's last item
                    if self.state != "done":
                        self.items.append(("poses", item))

    def _poses(self) -> dict[str, list[float]]:
        job = self.job
        return {} if job is None else base_poses(job.backend, job.world.robots)

    def _clock(self) -> float | None:
        job = self.job
        sim_time = getattr(job.backend, "sim_time", None) if job is not None else None
        return round(float(sim_time()), 3) if sim_time is not None else None

    def _new_keyframes(self) -> None:
        folder = self.run_dir / "keyframes"
        frames = sorted(p.name for p in folder.glob("*.png")) if folder.is_dir() else []
        for k in range(self.keyframes, len(frames)):
            self.push("keyframe", {"index": k, "name": frames[k]})
        self.keyframes = len(frames)


class RunManager:
    def __init__(
        self, runs_root: Path, step_gate: StepGate | None = None, fleet: FleetHost | None = None
    ) -> None:
        self.runs_root = runs_root
        self.step_gate = step_gate
        self.fleet = fleet
        self.live: dict[str, LiveRun] = {}
        self._lock = threading.Lock()

    def start(self, scenario: str, session: Session, spec: RunSpec) -> LiveRun:
        """Start a run in a worker thread; 409 while another run of the scenario goes on."""
        acting = session.robots or tuple(sorted(session.world.robots))
        wanted = frozenset((scenario, r) for r in acting)
        with self._lock:
            for other in self.live.values():
                if other.state != "done" and other.scenario == scenario:
                    raise ConsoleError(409, _busy(other, wanted))
            fleet = self.fleet
            if fleet is not None and fleet.spec.scenario == scenario and fleet.busy():
                raise ConsoleError(
                    409,
                    f"the fleet works on {scenario} (orders {', '.join(fleet.busy())} in hand);"
                    " give this goal as an order too (POST /api/orders), or wait until the "
                    "orders are done",
                )
            run_dir = self._new_folder(scenario)
            run = LiveRun(run_dir.name, run_dir, scenario, spec, wanted)
            self.live[run.id] = run
        threading.Thread(
            target=self._work, args=(run, session), name=f"run-{run.id}", daemon=True
        ).start()
        threading.Thread(target=run.watch_poses, name=f"poses-{run.id}", daemon=True).start()
        return run

    def going_on(self, scenario: str) -> LiveRun | None:
        """The run of ``scenario`` going on now, if any."""
        return next(
            (r for r in self.live.values() if r.state != "done" and r.scenario == scenario), None
        )

    def stop(self, run_id: str) -> LiveRun:
        run = self.live.get(run_id)
        if run is None:
            raise ConsoleError(404, f"run {run_id!r} is not running on this server")
        run.stop_requested.set()
        return run

    def _new_folder(self, scenario: str) -> Path:
        """A fresh folder runs_root/SCENARIO-TIME (then ~2, ~3, ... within the same second)."""
        name, n = f"{scenario}-{time.strftime('%Y%m%d-%H%M%S')}", 1
        while True:
            path = self.runs_root / (name if n == 1 else f"{name}~{n}")
            try:
                path.mkdir(parents=True)
                return path
            except FileExistsError:
                n += 1

    def _work(self, run: LiveRun, session: Session) -> None:
        run.state = "running"
        run.push("state", {"state": "running", "status": None})
        began = time.perf_counter()
        try:
            run.job = prepare_run(
                session, run.spec, run.run_dir, lambda p: LiveTrace(p, run), self._progress(run)
            )
            out = result_json(run.job.execute(), run.run_dir)
        except RunStopped:
            out = self._stopped(run, time.perf_counter() - began)
        except SkillplanError as e:
            out = _error(run, str(e))
        except Exception as e:  # a bug: reported in the run, logged with its traceback
            log.exception("run %s failed", run.id)
            out = _error(run, f"internal error ({type(e).__name__}: {e}); see the server log")
        finally:
            if run.job is not None:
                run.job.trace.close()
        write_json(run.run_dir / "result.json", out)
        run.result = out
        run.finish({"state": "done", "status": out["status"]})

    def _progress(self, run: LiveRun) -> Callable[[int, int, SkillCall, float], None]:
        def progress(k: int, n: int, call: SkillCall, elapsed: float) -> None:
            if self.step_gate is not None:
                self.step_gate(run.id, k)
            if run.stop_requested.is_set():
                raise RunStopped
            step = {"k": k, "n": n, "robot": str(call.binding.get("robot", "")), "call": str(call)}
            run.push("progress", {**step, **call.to_json(), "elapsed_s": round(elapsed, 3)})

        return progress

    def _stopped(self, run: LiveRun, elapsed: float) -> dict[str, Any]:
        assert run.job is not None  # RunStopped comes from the executor's progress callback
        trace = run.job.trace
        done = len(run.job.steps)
        message = f"stopped by the operator after step {done}; every committed step is kept"
        result = stopped(run.job, message, elapsed)
        trace.write(
            "end",
            status="stopped",
            message=message,
            reached=list(result.reached),
            unmet=list(result.unmet),
            replans=result.replans,
        )
        return {**result_json(result, run.run_dir), "status": "stopped"}


def base_poses(backend: Any, robots: Iterable[str]) -> dict[str, list[float]]:
    """The robots' base poses [x, y, yaw] in the sim's physics now (read from its base joints:
    safe beside the stepping thread); {} with the symbolic backend, whose robots move when
    their steps commit."""
    if getattr(backend, "name", None) != "sim":
        return {}
    out = {}
    for rid in sorted(robots):
        pose = backend.primitives(rid).base_pose()
        out[rid] = [round(pose.position[0], 3), round(pose.position[1], 3), round(pose.yaw, 3)]
    return out


def _busy(other: LiveRun, wanted: frozenset[tuple[str, str]]) -> str:
    """Why a run cannot start while ``other`` goes on, and the ways out."""
    mine = sorted(r for _, r in wanted)
    held = sorted(r for _, r in other.robots)
    shared = sorted(set(mine) & set(held))
    who = f"robot {shared[0]} is busy" if shared else f"{other.scenario} is busy"
    return (
        f"{who} with run {other.id} ({other.state}, robots {', '.join(held)}); a run has the "
        f"scenario's floor to itself (a second run would move the same objects in a world of "
        f"its own). Wait for it to end, stop it (POST /api/runs/{other.id}/stop), or give the "
        "goal as an order (POST /api/orders): orders share one fleet and are planned into "
        "its schedule"
    )


def _error(run: LiveRun, message: str) -> dict[str, Any]:
    return {
        "status": "error",
        "message": message,
        "goal": [],
        "steps": [],
        "run_dir": str(run.run_dir),
    }
