"""/api/runs: start a run, its state, its live events, stop it; the run folders' history."""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator
from typing import Annotated, Any

from fastapi import APIRouter, Depends
from fastapi.responses import FileResponse, StreamingResponse

from planner.console import adapter
from planner.console.errors import ConsoleError
from planner.console.models import RunCreated, RunList, RunRequest, RunState, Stopped, WorldView
from planner.console.runs import Item, LiveRun
from planner.console.state import Console, console

router = APIRouter(prefix="/api/runs", tags=["runs"])
Dep = Annotated[Console, Depends(console)]
POLL_S = 0.05  # how often a live event stream looks for new items [s]
HEARTBEAT_S = 15.0  # a comment line this often keeps proxies from closing a quiet stream [s]


@router.post("", status_code=202)
def start_run(body: RunRequest, c: Dep) -> RunCreated:
    """Plan and execute the goal in the background (409 when one of its robots is busy).
    Its folder is runs_root/ID, the same as `skillplan run --run-dir` writes."""
    session = c.catalogue.session(body.scenario, body.robot)
    adapter.parse(session, body.goal)  # a bad goal is a 4xx now, not a failed run later
    options = body.options()  # and so are bad faults
    source = c.catalogue.entry(body.scenario).source
    spec = adapter.RunSpec(source, body.robot, body.goal, options, body.video)
    return RunCreated(id=c.runs.start(body.scenario, session, spec).id)


@router.get("")
def list_runs(c: Dep) -> RunList:
    """Every run folder of the runs root, newest first, with its result."""
    return RunList(runs=[_state(c, run_id) for run_id in c.history.recent()])


@router.get("/{run_id}")
def get_run(run_id: str, c: Dep) -> RunState:
    """The `skillplan run --json` object plus "state": queued | running | done."""
    return _state(c, run_id)


@router.post("/{run_id}/stop")
def stop_run(run_id: str, c: Dep) -> Stopped:
    """Stop between steps: the step under way finishes and is committed, then the run ends
    with status "stopped"."""
    run = c.runs.stop(run_id)
    said = "already done" if run.state == "done" else "stopping after the current step"
    return Stopped(id=run.id, state=run.state, message=said)


@router.get("/{run_id}/events", response_class=StreamingResponse)
async def run_events(run_id: str, c: Dep, after: int = 0) -> StreamingResponse:
    """Server-sent events, live: ``trace`` (each trace.jsonl record), ``progress`` (a step
    starts), ``world`` (the world model after it), ``keyframe``, ``state``; from item
    ``after`` on. The stream ends when the run is done. A run of the history replays its
    trace."""
    run = c.runs.live.get(run_id)
    if run is None:
        items = [("trace", record) for record in c.history.trace(run_id)]
        stream = _replay(items, after)
    else:
        stream = _live(run, after)
    headers = {"Cache-Control": "no-cache", "X-Accel-Buffering": "no"}
    return StreamingResponse(stream, media_type="text/event-stream", headers=headers)


@router.get("/{run_id}/trace")
def run_trace(run_id: str, c: Dep) -> list[dict[str, Any]]:
    """The run's trace.jsonl records."""
    return c.history.trace(run_id)


@router.get("/{run_id}/world")
def run_world(run_id: str, c: Dep) -> WorldView:
    """The robots' world model of a live run, as it is now."""
    run = c.runs.live.get(run_id)
    view = run.view if run is not None else None
    if view is None:
        raise ConsoleError(404, f"run {run_id!r} has no live world on this server")
    return WorldView(**view)


@router.get("/{run_id}/keyframes/{index}", response_class=FileResponse)
def run_keyframe(run_id: str, index: int, c: Dep) -> FileResponse:
    """Keyframe ``index`` (0-based, in the order written) of a sim run: a PNG."""
    return FileResponse(c.history.keyframe(run_id, index), media_type="image/png")


@router.get("/{run_id}/video", response_class=FileResponse)
def run_video(run_id: str, c: Dep) -> FileResponse:
    """The run's video (sim backend, started with "video": true): an MP4."""
    path = c.history.video(run_id)
    if path is None:
        raise ConsoleError(404, f"run {run_id!r} has no video; start a sim run with video on")
    return FileResponse(path, media_type="video/mp4")


def _state(c: Console, run_id: str) -> RunState:
    """A run's state: a live run's from this server while it runs (its steps as they commit),
    else its folder's (the folder is the record: a run continued by `skillplan run --resume`
    shows what that made of it)."""
    run = c.runs.live.get(run_id)
    if run is None or run.state == "done":
        return RunState(**c.history.summary(run_id), live=run is not None)
    data: dict[str, Any] = {"id": run.id, "state": run.state, "goal_text": run.spec.goal}
    data |= {
        "scenario": run.scenario,
        "backend": run.spec.options.backend,
        "keyframes": run.keyframes,
        "steps": run.steps(),
    }
    return RunState(**data, live=True)


def _sse(index: int, item: Item) -> str:
    kind, data = item
    return f"id: {index}\nevent: {kind}\ndata: {json.dumps(data, default=str)}\n\n"


async def _replay(items: list[Item], after: int) -> AsyncIterator[str]:
    for k in range(after, len(items)):
        yield _sse(k, items[k])


async def _live(run: LiveRun, after: int) -> AsyncIterator[str]:
    index, quiet = after, 0.0
    while True:
        items, done = run.since(index)
        for item in items:
            yield _sse(index, item)
            index += 1
        if done and not items:
            return
        if not items:
            await asyncio.sleep(POLL_S)
            quiet += POLL_S
            if quiet >= HEARTBEAT_S:
                quiet = 0.0
                yield ": still running\n\n"
        else:
            quiet = 0.0
