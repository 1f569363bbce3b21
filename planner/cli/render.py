"""`skillplan render SCENARIO [--robot NAME] -o FILE.png`: a picture of the simulated scene."""

from __future__ import annotations

import argparse

from planner.cli.common import EXIT_OK, add_scenario, say
from planner.execution.session import load_scenario_world


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "render",
        help="render the scenario's MuJoCo scene to a PNG",
        description=(
            "Build the MuJoCo scene of a scenario (robots at their start poses, objects on their"
            " surfaces), let it settle, and render it offscreen to a PNG."
        ),
    )
    add_scenario(p)
    p.add_argument("-o", "--output", required=True, metavar="FILE.png", help="the PNG to write")
    p.add_argument(
        "--camera",
        metavar="NAME",
        help="a robot id (its main camera) or a scene camera name; default: an overview",
    )
    p.add_argument("--width", type=int, default=1280, help="image width [px] (default 1280)")
    p.add_argument("--height", type=int, default=720, help="image height [px] (default 720)")
    p.add_argument("--seed", type=int, default=0, help="scene seed (default 0)")
    p.add_argument(
        "--settle",
        type=float,
        default=0.5,
        metavar="S",
        help="simulated seconds to run before rendering (default 0.5)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from robots.sim.sensing.render import render_png
    from robots.sim.world.scene import build_scene

    world = load_scenario_world(args.scenario, args.robot)
    scene = build_scene(world, seed=args.seed)
    scene.step(max(0, round(args.settle / scene.model.opt.timestep)))
    path = render_png(scene, args.output, args.camera, args.width, args.height)
    say(f"wrote {path}")
    return EXIT_OK
