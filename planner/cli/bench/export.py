"""`skillplan bench export FAMILY --sizes SPEC --seed N --out DIR`: write an IPC-style suite.

FAMILY is one family or several, comma-separated (logistics, multi-robot, pr2). SPEC lists sizes
as STATIONSxOBJECTSxGOALS, comma-separated: "3x5x2,8x20x5" is two problems per family, one with 3
stations (a table each), 5 boxes and 2 "box on table" goals, one with 8 / 20 / 5. The folder gets
one domain-<tag>.pddl per capability set of the acting robots, p01.pddl ... and manifest.json.
The same arguments give byte-identical files; a non-empty --out is refused (exit 2).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from planner.bench.planning.suite import Suite, export_suite
from planner.cli.common import EXIT_OK, command, say
from scenarios.families import DEFAULT_SPEC, FAMILIES, family, parse_spec

ABOUT = "write an IPC-style suite (domains, problems, manifest) of generated families"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "export", ABOUT, __doc__)
    add_suite_options(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="a new or empty folder")
    p.set_defaults(run=run)


def add_suite_options(p: argparse.ArgumentParser, positional: bool = True) -> None:
    if positional:
        p.add_argument(
            "family",
            metavar="FAMILY",
            help=f"family or families, comma-separated: {', '.join(FAMILIES)}",
        )
    p.add_argument(
        "--sizes",
        default=DEFAULT_SPEC,
        metavar="SPEC",
        help=f"STATIONSxOBJECTSxGOALS,... (default {DEFAULT_SPEC})",
    )
    p.add_argument("--seed", type=int, default=1, help="generator seed (default 1)")
    p.add_argument(
        "--unsolvable",
        action="store_true",
        help="add one unsolvable instance per family and size (a goal on an idle robot's platform)",
    )


def suite_from_args(args: argparse.Namespace, names: str, out: Path) -> Suite:
    families = [family(n.strip()).name for n in names.split(",")]
    return export_suite(families, parse_spec(args.sizes), args.seed, out, args.unsolvable)


def run(args: argparse.Namespace) -> int:
    suite = suite_from_args(args, args.family, args.out)
    domains = sorted({p.domain for p in suite.problems})
    say(f"wrote {len(suite.problems)} problems, {len(domains)} domains to {args.out}")
    for d in domains:
        print(d)
    return EXIT_OK
