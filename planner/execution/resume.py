"""Resuming a run after a crash: the run folder's world store holds the belief (the world model)
after the last committed step, and ``physics/step-NNNN.npz`` the truth (the simulated world's
physics; ``.json``, the ground-truth world, with the symbolic backend) after it; the run
continues from there for the same goal.

The checkpoint of a step is written before the step is committed to the world store, so every
committed step has one (a checkpoint of a step that a crash kept from being committed is
ignored). A fault is written to the trace before it changes the truth, with the steps committed
by then (``after_step``): the faults written after the last committed step are not in its
checkpoint, and the lasting ones (an object moved or taken away) are made again in the truth
restored (:func:`lost_disturbances`), so the resumed run meets the world as it was at the
crash."""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from domain.errors import BadInputError, StoreError
from domain.store.world_store import WorldStore
from planner.execution.run_dir import RUN_FORMAT, RUN_VERSION
from skills.faults import Disturbance, FaultPlan, parse_faults


@dataclass(frozen=True)
class RunFolder:
    path: Path
    meta: dict[str, Any]


def open_run_folder(path: Path) -> RunFolder:
    """The run folder's metadata, checked: a folder of another version or a corrupt one is
    refused with a message; nothing in it is changed."""
    meta_path = path / "run.json"
    if not path.is_dir():
        raise BadInputError(f"run folder {path} does not exist")
    if not meta_path.is_file() or not (path / "world.sqlite").is_file():
        raise BadInputError(
            f"{path} is not a skillplan run folder (run.json and world.sqlite are missing)"
        )
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise StoreError(f"{meta_path} is corrupt ({e}); the run cannot be resumed") from e
    if not isinstance(meta, dict) or meta.get("format") != RUN_FORMAT:
        raise StoreError(f"{meta_path} is not a skillplan run description")
    if meta.get("version") != RUN_VERSION:
        raise StoreError(
            f"{path} was written by another version of skillplan (run format version {meta.get('version')!r}, this one reads {RUN_VERSION}); resume it with that version"
        )
    for key in ("scenario", "goal", "backend"):
        if not isinstance(meta.get(key), str):
            raise StoreError(f"{meta_path}: {key} is missing; the run cannot be resumed")
    return RunFolder(path, meta)


def read_trace(trace: Path) -> list[dict[str, Any]]:
    """The trace's events (a last line cut by a crash is left out)."""
    events: list[dict[str, Any]] = []
    if trace.is_file():
        for line in trace.read_text(encoding="utf-8", errors="replace").splitlines():
            try:
                event = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut by the crash
            if isinstance(event, dict):
                events.append(event)
    return events


def fired_faults(events: list[dict[str, Any]]) -> Counter[str]:
    """How often each fault kind already fired, from trace records without a fault index (a
    run folder of an older version)."""
    fired: Counter[str] = Counter()
    for event in events:
        if event.get("event") == "fault" and Disturbance.from_json(event) is None:
            fired[str(event.get("what", "")).split(":")[0]] += 1
    return fired


def resumed_faults(folder: RunFolder) -> FaultPlan:
    """The run's fault plan with the faults that already fired marked as such."""
    plan = parse_faults(folder.meta.get("faults"), int(folder.meta.get("seed", 0)))
    events = read_trace(folder.path / "trace.jsonl")
    for event in events:
        d = Disturbance.from_json(event) if event.get("event") == "fault" else None
        if d is not None and 0 <= d.fault < len(plan.faults):
            plan.faults[d.fault].fired = True
    fired = fired_faults(events)
    for fault in plan.faults:
        if fired[fault.kind] > 0 and not fault.fired:
            fired[fault.kind] -= 1
            fault.fired = True
    return plan


def lost_disturbances(events: list[dict[str, Any]], step: int) -> list[Disturbance]:
    """The lasting disturbances written to the trace after step ``step`` was committed, in the
    order they fired: the truth checkpointed with that step does not have them."""
    lost = []
    for event in events:
        after = event.get("after_step")
        d = Disturbance.from_json(event) if event.get("event") == "fault" else None
        if d is not None and d.lasting and isinstance(after, int) and after >= step:
            lost.append(d)
    return lost


def open_store(folder: RunFolder) -> WorldStore:
    return WorldStore.open(folder.path / "world.sqlite")


PHYSICS = "physics"  # the run folder's checkpoints of the truth


def physics_path(run_dir: Path, step: int, suffix: str = ".npz") -> Path:
    """The checkpoint of the truth after ``step``: ``.npz`` the physics, ``.json`` the symbolic
    backend's ground-truth world."""
    return run_dir / PHYSICS / f"step-{step:04d}{suffix}"


def save_physics(backend: object, store: WorldStore) -> None:
    """Checkpoint the backend's truth for the step about to be committed."""
    save = getattr(backend, "checkpoint", None)
    if save is not None:
        suffix = getattr(backend, "checkpoint_suffix", ".npz")
        path = physics_path(store.path.parent, store.last_step() + 1, suffix)
        path.parent.mkdir(exist_ok=True)
        save(path)


def restore_physics(backend: object, folder: RunFolder, step: int) -> bool:
    """Put the truth of ``step`` back into the backend; False when the run has no checkpoint of
    it (step 0, or a run folder of a version without checkpoints)."""
    restore = getattr(backend, "restore", None)
    path = physics_path(folder.path, step, getattr(backend, "checkpoint_suffix", ".npz"))
    if restore is None or not path.is_file():
        return False
    restore(path)
    return True


def in_flight(trace: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The steps a trace shows started and never ended (in flight at a crash), per robot."""
    open_: dict[str, dict[str, Any]] = {}
    for e in trace:
        if e.get("event") == "step_start":
            open_[str(e["robot"])] = e
        elif e.get("event") == "step_end":
            open_.pop(str(e["robot"]), None)
        elif e.get("event") == "resume":
            open_.clear()
    return [
        {"robot": r, "plan_step": e["plan_step"], "t": e["t"]} for r, e in sorted(open_.items())
    ]
