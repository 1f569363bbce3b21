"""`skillplan bench fleet`: generated warehouse floors (a grid of stations, Little Helpers and
PR2s alternating, "box on table" goals) planned by the CP-SAT fleet model (``auto``), with its
makespan, proven bound and gap, the robots doing work and the planning time, against the Fast
Downward driver and the temporal engine on the same problems (see planner/bench/fleet.py);
with --replan, the replanning time after a failure a third of the way into the plan, warm-started
from the remaining plan. A table with ratios, and results.csv, results.json and fleet.png in
--out (default ./bench-fleet); the two results files are written again after each floor, so an
interrupted bench (Ctrl-C: exit 130) keeps the floors it finished. Progress on stderr, one line
per floor. With --lab, the same floors as a Downward Lab experiment in --out (experiment.py, one
lab run per floor: planner/bench/fleet_lab.py).

With --backend sim: warehouse floors that MuJoCo can run (scenarios/warehouse.py: two rows of
stations along an aisle, 4 and 6 robots by default, one "part on table" goal per robot), each
run by the executor in the physics as `skillplan run` does; per floor whether every goal was
reached, planned and executed makespan, robot-robot contacts, objects lost, replans and wall
time (planner/bench/sim/fleet.py); under the table, each robot model's duration figures as the
floors' steps took them (calls, mean and median against the profile's value:
planner/bench/sim/figures.py); results.csv, results.json (with each floor's figures), and per
floor its scenario file (floor-rN-sS.toml) and its steps planned and executed (floor-rN-sS.json)
in --out."""

from __future__ import annotations

import argparse
from pathlib import Path

from domain.errors import BadInputError
from planner.bench.fleet import (
    FleetRow,
    Floor,
    Settings,
    describe,
    floors,
    format_table,
    run_all,
    write,
)
from planner.cli.common import EXIT_FAILED, EXIT_OK, command, say


def _ints(text: str) -> list[int]:
    try:
        out = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise BadInputError(
            f"expected a comma-separated list of integers, found {text!r}"
        ) from None
    if not out or min(out) < 1:
        raise BadInputError(f"expected positive integers (like 8,10), found {text!r}")
    return out


ABOUT = "the fleet model vs the FD driver on generated warehouse floors"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "fleet", ABOUT, __doc__)
    p.add_argument(
        "--robots", default=None, help="fleet sizes (default 8,10; with --backend sim 4,6)"
    )
    p.add_argument(
        "--goals",
        default=None,
        help="goal counts (default 12,16; with --backend sim one goal per robot)",
    )
    p.add_argument(
        "--seeds", type=int, default=None, help="floors per size (default 5; with --backend sim 3)"
    )
    p.add_argument(
        "--first-seed",
        type=int,
        default=0,
        metavar="N",
        help="the first floor's seed (default 0): seeds N to N + SEEDS - 1, e.g. floors no "
        "table of the docs has",
    )
    p.add_argument(
        "--backend",
        default="symbolic",
        choices=("symbolic", "sim"),
        help="symbolic: planned figures (the default); sim: warehouse floors run in MuJoCo "
        "(planner/bench/sim/fleet.py)",
    )
    p.add_argument(
        "--temporal-timeout",
        type=float,
        default=20.0,
        help="the temporal engine's time per floor [s] (default 20; 0: not run)",
    )
    p.add_argument(
        "--replan", action="store_true", help="also time a replan after a failure on each floor"
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=1,
        help=(
            "floors measured at once (default 1; the fleet model's search solves on two cores,"
            " so the planning times are the planners' own with 1)"
        ),
    )
    p.add_argument("--timeout", type=float, default=60.0, help="per classical planner call [s]")
    p.add_argument("--out", type=Path, default=Path("bench-fleet"), help="results folder")
    p.add_argument(
        "--lab",
        action="store_true",
        help="run the floors as a Downward Lab experiment in --out (experiment.py, one run a floor)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.seeds is None:
        args.seeds = 3 if args.backend == "sim" else 5
    if args.seeds < 1 or args.jobs < 1:
        raise BadInputError(f"--seeds and --jobs must be >= 1, found {args.seeds} and {args.jobs}")
    if args.first_seed < 0:
        raise BadInputError(f"--first-seed must be >= 0, found {args.first_seed}")
    if args.timeout <= 0 or args.temporal_timeout < 0:
        raise BadInputError("--timeout must be > 0 and --temporal-timeout >= 0 (0: not run)")
    if args.backend == "sim" and (args.replan or args.lab):
        flag = "--replan" if args.replan else "--lab"
        raise BadInputError(
            f"{flag} is for the symbolic floors; drop it with --backend sim (its floors replan "
            "when a step fails: the replans column)"
        )
    if args.backend == "sim":
        return _sim(args)
    robots, goals = _ints(args.robots or "8,10"), _ints(args.goals or "12,16")
    items = list(floors(robots, goals, args.seeds, args.first_seed))
    settings = Settings(args.timeout, args.temporal_timeout, args.replan)
    if args.lab:
        return _lab(args.out, items, args.jobs, settings)
    say(f"bench fleet: {len(items)} floors, {args.jobs} at a time; rows so far in {args.out}")
    done: dict[Floor, FleetRow] = {}

    def progress(k: int, n: int, row: FleetRow) -> None:
        say(f"[{k}/{n}] {describe(row)}")
        done[Floor(row.robots, row.goals, row.seed)] = row
        write([done[f] for f in items if f in done], args.out, png=False)  # kept if stopped

    rows = run_all(items, settings, args.jobs, progress)
    print(format_table(rows))
    for path in write(rows, args.out):
        say(f"wrote {path}")
    return EXIT_OK


def _lab(out: Path, items: list[Floor], jobs: int, settings: Settings) -> int:
    """The floors as a Downward Lab experiment in ``out`` (see planner/bench/fleet_lab.py)."""
    from planner.bench.fleet_lab import STEPS, run_steps, write_script

    out.mkdir(parents=True, exist_ok=True)
    script = write_script(out, items, jobs, settings)
    say(f"wrote {script}; running steps {' '.join(STEPS)}")
    code = run_steps(script)
    summary = out / "summary.txt"
    if code != 0 or not summary.is_file():
        say(f"lab experiment failed (exit {code}); see {out / 'exp'}")
        return EXIT_FAILED
    print(summary.read_text(encoding="utf-8"), end="")
    return EXIT_OK


def _sim(args: argparse.Namespace) -> int:
    from planner.bench.sim import fleet as sim

    robots = _ints(args.robots) if args.robots else list(sim.SIZES)
    goals = _ints(args.goals) if args.goals else []
    items = list(sim.floors(robots, goals, args.seeds, args.first_seed))
    args.out.mkdir(parents=True, exist_ok=True)
    say(f"bench fleet --backend sim: {len(items)} floors, {args.jobs} at a time")
    done: list[sim.SimFleetRow] = []

    def progress(k: int, n: int, row: sim.SimFleetRow) -> None:
        say(f"[{k}/{n}] {sim.describe(row)}")
        done.append(row)
        sim.write(done, args.out)  # the floors run so far, kept if the bench is stopped

    rows = sim.run_all(items, args.jobs, args.out, progress)
    print(sim.format_table(rows))
    for path in sim.write(rows, args.out):
        say(f"wrote {path}")
    return EXIT_OK
