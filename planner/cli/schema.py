"""`skillplan schema scenario [--out FILE]`: the JSON Schema (draft 7) of a skillplan file format,
generated from the models that validate it; an editor that knows it checks scenario files as they
are typed (docs/scenarios.md)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from domain.store.atomic_file import write_atomic
from planner.cli.common import EXIT_OK, say
from scenarios.schema import scenario_json_schema

SCHEMAS: dict[str, Callable[[], dict[str, Any]]] = {"scenario": scenario_json_schema}


def add_parser(sub: argparse._SubParsersAction) -> None:
    about = "print the JSON Schema of the scenario file format (for editors)"
    text = "Print the JSON Schema (draft 7) of a skillplan file format, generated from the models that validate it; an editor that knows it checks scenario files as they are typed (docs/scenarios.md)."
    p = sub.add_parser("schema", help=about, description=text)
    p.add_argument("format", choices=sorted(SCHEMAS), help="the file format")
    p.add_argument("--out", metavar="FILE", help="write the schema to FILE instead of stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    text = json.dumps(SCHEMAS[args.format](), indent=2) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        write_atomic(args.out, text.encode("utf-8"))
        say(f"wrote {args.out}")
    return EXIT_OK
