"""`skillplan scenarios`: the bundled scenarios, one line each."""

from __future__ import annotations

import argparse

from planner.cli.common import EXIT_OK
from scenarios.loader import bundled


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "scenarios", help="list the bundled scenarios", description="List the bundled scenarios."
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    names = bundled()
    width = max(map(len, names))
    for name, description in names.items():
        print(f"{name:<{width}}  {description}")
    return EXIT_OK
