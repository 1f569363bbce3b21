"""`skillplan bench primitives`: physics speed, IK, OMPL and collision-check timings per robot."""

from __future__ import annotations

import argparse
import sys

from domain.world.model import World
from planner.cli.common import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "primitives",
        help="time the simulated primitives (physics, IK, OMPL, collision checks)",
        description=(
            "For each robot model: the physics real-time factor of the rotor_press scene, IK time"
            " per iteration with clarabel and daqp, OMPL planning time and success over tabletop"
            " queries with obstacles, and the time of one MuJoCo collision check."
        ),
    )
    p.add_argument(
        "--robot",
        action="append",
        metavar="MODEL",
        help="robot model to benchmark (repeatable; default: every model)",
    )
    p.add_argument("--queries", type=int, default=20, help="OMPL queries per robot (default 20)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from planner.execution.session import load_scenario_world
    from robots.profiles import get_profile
    from robots.sim.bench import format_table, run_bench

    for name in args.robot or []:
        get_profile(name)  # unknown names fail here, listing the known ones

    def progress(msg: str) -> None:
        sys.stderr.write(f"bench primitives: {msg}\n")
        sys.stderr.flush()

    def physics_world(model: str) -> World:
        return load_scenario_world("rotor_press", model)

    rows = run_bench(physics_world, args.robot, args.queries, progress)
    print(format_table(rows))
    from planner.bench.sim.reach_cost import format_cost, reach_check_cost

    print(format_cost(reach_check_cost()))
    return EXIT_OK
