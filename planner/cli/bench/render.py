"""`skillplan bench render`: memory, frame time and video speed, render settings before issue 13
against the lean ones."""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from domain.errors import BadInputError
from planner.cli.common import EXIT_OK

if TYPE_CHECKING:
    from planner.bench.sim.render import Command
    from robots.sim.world.scene import Scene

SIM_GOAL = ("rotor_press", "box on press table")
VIDEO_GOAL = (
    "factory_small",
    "finished pump on packing table and full rotor box on assembly table",
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "render",
        help="what rendering costs a run: memory, frame time, video real-time factor",
        description=(
            "Runs `skillplan run` commands as child processes with the render settings before"
            " issue 13 (SKILLPLAN_RENDER=before: one 3840x2160 buffer, 8192 px shadow map,"
            " frames drawn between physics steps) and the lean ones (SKILLPLAN_RENDER=lean),"
            " side by side: the peak resident memory of a sim run with keyframes, of the same"
            " run with rendering off and of a symbolic run; the real-time factor of a --video"
            " run (simulated seconds over wall seconds, with the load average around it); and"
            " the time of one frame drawn with each setting. Progress goes to stderr."
        ),
    )
    p.add_argument(
        "--scenario", default=SIM_GOAL[0], help=f"scenario of the sim runs (default {SIM_GOAL[0]})"
    )
    p.add_argument("--goal", default=SIM_GOAL[1], help=f"their goal (default {SIM_GOAL[1]!r})")
    p.add_argument(
        "--video-scenario",
        default=VIDEO_GOAL[0],
        help=f"scenario of the --video run (default {VIDEO_GOAL[0]})",
    )
    p.add_argument(
        "--video-goal", default=VIDEO_GOAL[1], help=f"its goal (default {VIDEO_GOAL[1]!r})"
    )
    p.add_argument("--no-video", action="store_true", help="skip the (long) --video runs")
    p.add_argument(
        "--repeat", type=int, default=1, help="runs of each command per setting (default 1)"
    )
    p.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="keep the run folders, videos and logs here (default: a temporary folder)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from planner.bench.sim.render import format_table, run_bench
    from planner.execution.session import load_scenario_world
    from robots.sim.world.scene import build_scene

    if args.repeat < 1:
        raise BadInputError(f"--repeat must be >= 1, found {args.repeat}")
    if args.out is not None and args.out.exists() and any(args.out.iterdir()):
        raise BadInputError(f"--out {args.out} is not empty; give a new or empty folder")
    load_scenario_world(args.scenario)  # bad names fail here, before any child runs
    load_scenario_world(args.video_scenario)
    commands = _commands(args)

    def progress(msg: str) -> None:
        sys.stderr.write(f"bench render: {msg}\n")
        sys.stderr.flush()

    def frame_scene() -> Scene:
        scene = build_scene(load_scenario_world(args.video_scenario), seed=0)
        scene.step(250)  # settled
        return scene

    root = args.out or Path(tempfile.mkdtemp(prefix="skillplan-bench-render-"))
    try:
        bench = run_bench(commands, frame_scene, args.repeat, progress, root)
    finally:
        if args.out is None:
            shutil.rmtree(root, ignore_errors=True)
    print(format_table(bench, commands))
    return EXIT_OK


def _commands(args: argparse.Namespace) -> list[Command]:
    from planner.bench.sim.render import Command

    sim = ("run", args.scenario, "--goal", args.goal, "--run-dir", "{dir}/run", "--json")
    out = [
        Command(f"{args.scenario} sim + keyframes", sim, rss_target="< 400 MB"),
        Command(f"{args.scenario} sim, rendering off", sim, modes=("off", "off")),
        Command(
            f"{args.scenario} symbolic", (*sim, "--backend", "symbolic"), rss_target="< 250 MB"
        ),
    ]
    if not args.no_video:
        video = (
            "run",
            args.video_scenario,
            "--goal",
            args.video_goal,
            "--video",
            "{dir}/run.mp4",
            "--run-dir",
            "{dir}/run",
            "--json",
        )
        out.append(Command(f"{args.video_scenario} --video", video, rtf_target=">= 2x"))
    return out
