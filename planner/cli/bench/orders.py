"""`skillplan bench orders`: orders arriving while the fleet works (Poisson arrivals on the
simulated clock), planned into the running plan ("merged", planner.orders.Fleet) against the
same arrivals run one at a time on an idle fleet ("batch"): throughput (orders/hour), latency
p50/p95 (submitted -> done), robot utilisation, lost and duplicated objects (from the truth),
orders done, failed and refused. See planner/bench/orders.py. The run folders of both fleets
stay in --out (default: a temporary folder)."""

from __future__ import annotations

import argparse
from pathlib import Path

from domain.errors import BadInputError
from planner.bench.orders import bench, format_table
from planner.cli.common import EXIT_OK, add_json, command, emit_json, say

ABOUT = "orders arriving while the fleet works: merged into the running plan vs one at a time"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "orders", ABOUT, __doc__)
    p.add_argument("--scenario", default="factory_trio", help="scenario (default factory_trio)")
    p.add_argument("--orders", type=int, default=40, help="orders generated (default 40)")
    p.add_argument(
        "--rate", type=float, default=2.0, help="arrivals per minute, simulated (default 2)"
    )
    p.add_argument("--backend", default="symbolic", choices=("symbolic", "sim"))
    p.add_argument("--seed", type=int, default=0, help="arrivals, faults and sampling")
    p.add_argument("--jobs", type=int, default=1, help="accepted for symmetry; runs one at a time")
    p.add_argument("--out", type=Path, help="folder for the two fleets' run folders")
    add_json(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.orders < 1:
        raise BadInputError(f"--orders must be >= 1, found {args.orders}")
    if not args.rate > 0:
        raise BadInputError(f"--rate must be > 0 orders a minute, found {args.rate}")
    if args.out is not None and args.out.exists() and any(args.out.iterdir()):
        raise BadInputError(f"--out {args.out} exists and is not empty; choose a new folder")
    say(
        f"bench orders: {args.orders} orders at {args.rate}/min on {args.scenario} ({args.backend})"
    )
    result = bench(args.scenario, args.orders, args.rate, args.backend, args.seed, args.out)
    if args.json:
        emit_json(result)
    else:
        print(format_table(result))
    return EXIT_OK
