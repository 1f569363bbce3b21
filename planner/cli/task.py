"""`skillplan task`: run a paper-style task script (FILE:FUNCTION) on the scenario's robot."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from domain.errors import BadInputError
from domain.store.journal import JournalEntry
from domain.store.world_store import WorldStore
from domain.world.entities import Missing, OnSurface
from domain.world.model import World
from planner.cli.common import (
    EPILOG,
    EXIT_FAILED,
    EXIT_OK,
    add_json,
    add_scenario,
    add_video,
    emit_json,
    say,
)
from planner.execution.backends import BACKENDS, DEFAULT_BACKEND, BackendOptions, make_backend
from planner.execution.run_dir import new_run_dir, run_meta, write_json
from planner.execution.session import open_session
from planner.execution.task_runner import load_function, run_task
from planner.execution.trace import Trace
from scenarios.loader import scenario_ref
from skills.faults import parse_faults
from skills.results import SkillResult


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "task",
        help="run a task script",
        description="Run a task script: a Python function calling drive_to_station, get_object_id, pick_up and place (skills.task_api).",
        epilog=EPILOG,
    )
    add_scenario(p)
    p.add_argument(
        "target",
        metavar="FILE:FUNCTION",
        help="the script and the function in it, e.g. examples/get_box_of_rotor_caps.py:get_box_of_rotor_caps",
    )
    p.add_argument(
        "--backend",
        default=DEFAULT_BACKEND,
        choices=sorted(BACKENDS),
        help=f"execution backend (default {DEFAULT_BACKEND})",
    )
    p.add_argument("--faults", metavar="SPEC", help="faults to inject (see `skillplan run --help`)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument(
        "--run-dir", type=Path, metavar="DIR", help="run folder (default runs/SCENARIO-TIME)"
    )
    add_video(p)
    add_json(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    func = load_function(args.target)
    session = open_session(args.scenario, args.robot)
    world = session.world
    robot = session.robots[0] if session.robots else _only_robot(world)
    faults = parse_faults(args.faults, args.seed)
    run_dir = new_run_dir(args.run_dir, args.scenario)
    backend = make_backend(
        args.backend,
        world.copy(),
        session.profiles,
        BackendOptions(faults, args.seed, run_dir, args.video),
    )
    meta = run_meta(
        scenario=scenario_ref(args.scenario),
        robot=robot,
        task=args.target,
        backend=args.backend,
        seed=args.seed,
    )
    write_json(run_dir / "run.json", meta)
    trace = Trace(run_dir / "trace.jsonl")
    with WorldStore.create(run_dir / "world.sqlite", world, meta) as store:

        def commit(result: SkillResult) -> None:
            say(f"[step {store.last_step() + 1}] {result.describe()}")
            for event in backend.drain_events():
                trace.write("fault", what=event)
            trace.write("step", **result.to_json())
            now = time.time()
            store.commit(
                world,
                JournalEntry(
                    result.call.skill,
                    result.call.binding,
                    result.outcome.value,
                    now - result.duration_s,
                    now,
                    detail=result.to_json(),
                    wall_s=result.duration_s,
                ),
            )

        try:
            outcome = run_task(world, robot, session.profiles, backend, func, commit)
        finally:
            backend.close()
    results, error = outcome.results, outcome.error
    trace.write("end", status="failed" if error else "succeeded", message=error)
    trace.close()
    out = {
        "status": "failed" if error else "succeeded",
        "message": error,
        "steps": [r.to_json() for r in results],
        "objects": (objects := object_poses(world)),
        "run_dir": str(run_dir),
    }
    write_json(run_dir / "result.json", out)
    if args.json:
        emit_json(out)
    else:
        print(
            f"{out['status']}{': ' + error if error else ''} ({len(results)} skills; run folder {run_dir})"
        )
        for oid, where in objects.items():
            print(f"  {oid}: {where}")
    return EXIT_FAILED if error else EXIT_OK


def _only_robot(world: World) -> str:
    if len(world.robots) != 1:
        raise BadInputError(
            f"this scenario has several robots; choose one with --robot ({', '.join(sorted(world.robots))})"
        )
    return next(iter(world.robots))


def object_poses(world: World) -> dict[str, dict[str, Any]]:
    """Where each object is: surface and (x, y, yaw) in its frame, or the gripper holding it."""
    out: dict[str, dict[str, Any]] = {}
    for obj in world.objects.values():
        loc = obj.location
        if isinstance(loc, OnSurface):
            x, y, z = loc.local.position
            out[obj.id] = {
                "on": loc.surface,
                "x": round(x, 4),
                "y": round(y, 4),
                "z": round(z, 4),
                "yaw": round(loc.local.yaw, 4),
                "world": [round(v, 4) for v in world.object_pose(obj.id).position],
            }
        elif isinstance(loc, Missing):
            out[obj.id] = {"missing_from": loc.surface}
        else:
            out[obj.id] = {"held_by": loc.robot}
    return out
