"""`skillplan bench trials`: seeded physics trials of the pick-and-place tasks on both robots, with
randomised object poses (±5 cm, ±15 deg) and masses (0.3-1.5 kg), and the sim and wall time of
every skill and of the whole task.

Trials: the Little Helper runs the paper's rotor-cap script on rotor_press; the PR2 runs
examples/pr2_tabletop_task.py on pr2_tabletop and the rotor-cap goal on rotor_press (planned: no
platform). A trial succeeds when the object *in the simulation* rests on the target surface
within 3 cm of the target point.
"""

from __future__ import annotations

import argparse

from planner.bench.sim.pool import in_processes
from planner.bench.sim.trials import SPECS, Trial, format_tables, run_trial
from planner.cli.bench.sim_options import add_perception
from planner.cli.common import EXIT_FAILED, EXIT_OK, command, say

ABOUT = "seeded physics trials of the pick-and-place tasks"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "trials", ABOUT, __doc__)
    p.add_argument("--trials", type=int, default=20, help="trials per task (default 20)")
    p.add_argument(
        "--task",
        action="append",
        choices=sorted(SPECS),
        help="task to run (repeatable; default: all)",
    )
    p.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    add_perception(p)
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    names = args.task or list(SPECS)
    jobs = [(n, args.seed + k, args.perception) for n in names for k in range(args.trials)]
    trials: list[Trial] = []
    for trial in in_processes(run_trial, jobs, args.jobs):
        trials.append(trial)
        mark = "ok" if trial.ok else f"FAILED: {trial.failure}"
        say(f"[{len(trials)}/{len(jobs)}] {trial.spec} seed {trial.seed}: {mark}")
    print(format_tables(trials, names))
    return EXIT_OK if all(t.ok for t in trials) else EXIT_FAILED
