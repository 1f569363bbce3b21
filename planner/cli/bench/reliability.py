"""`skillplan bench reliability`: seeded sim episodes with random faults on rotor_press and
factory_small: success rate (of the episodes whose faults are recoverable), replans per episode,
objects lost or duplicated, wall time per episode, and the replanning latency (world update + new
plan). An episode whose goal object was taken out of the factory is not recoverable: it passes
when it ends with a plain "not found" failure."""

from __future__ import annotations

import argparse

from planner.bench.sim.pool import in_processes
from planner.bench.sim.reliability import Episode, format_table, passed, run_episode
from planner.cli.bench.sim_options import add_perception
from planner.cli.common import EXIT_FAILED, EXIT_OK, say


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "reliability", help="seeded sim episodes with random faults", description=__doc__
    )
    p.add_argument("--episodes", type=int, default=50, help="episodes (default 50)")
    p.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    add_perception(p)
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    seeds = list(range(args.seed, args.seed + args.episodes))
    episodes: list[Episode] = []
    for ep in in_processes(run_episode, [(s, args.perception) for s in seeds], args.jobs):
        episodes.append(ep)
        mark = "ok" if ep.ok else f"FAILED: {ep.message}"
        say(
            f"[{len(episodes)}/{len(seeds)}] seed {ep.seed} {ep.scenario} '{ep.goal}' "
            f"faults {ep.faults}: {ep.status}, {ep.replans} replans; {mark}"
        )
    print(format_table(episodes))
    return EXIT_OK if passed(episodes) else EXIT_FAILED
