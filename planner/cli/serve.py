"""`skillplan serve`: the operator's web console (FastAPI on uvicorn)."""

from __future__ import annotations

import argparse
import ipaddress
from pathlib import Path

from domain.errors import BadInputError
from planner.cli.common import EPILOG, EXIT_OK, say
from planner.console.settings import MAX_UPLOAD_BYTES

LOCAL_HOSTS = {"localhost"}
SHUTDOWN_S = 3  # [s] the open requests get to end after Ctrl-C


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "serve",
        help="the web console: goal, plan, live run, map, world table, history, orders",
        description="Serve the operator's console: a web page to state a goal, see how it "
        "resolves and its plan, run it on the sim or symbolic backend and watch the robots and "
        "the world, give orders to one long-lived fleet while it works (its folder RUNS/fleet-SCENARIO; a "
        "restart continues it), and the JSON API behind it (OpenAPI at /api/openapi.json).",
        epilog=EPILOG,
    )
    p.add_argument(
        "scenario",
        metavar="SCENARIO",
        nargs="?",
        help="the scenario shown first: a bundled name or a path to a .toml file",
    )
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    p.add_argument(
        "--token",
        metavar="TOKEN",
        help="require 'Authorization: Bearer TOKEN' on every API call; needed for any --host "
        "other than the loopback",
    )
    p.add_argument(
        "--runs",
        type=Path,
        default=Path("runs"),
        metavar="DIR",
        help="the run folders: where runs go and the history comes from (default runs)",
    )
    p.add_argument(
        "--max-upload",
        type=int,
        default=MAX_UPLOAD_BYTES,
        metavar="BYTES",
        help=f"largest request body, e.g. an uploaded scenario (default {MAX_UPLOAD_BYTES})",
    )
    p.add_argument(
        "--fleet-backend",
        choices=("symbolic", "sim"),
        default="symbolic",
        help="the backend of the fleet that takes orders (/api/orders, `skillplan order`; "
        "default symbolic)",
    )
    p.add_argument(
        "--pace",
        type=float,
        default=1.0,
        metavar="X",
        help="the fleet's clock runs at most X simulated seconds per second (default 1: real "
        "time; 0: as fast as it computes)",
    )
    p.set_defaults(run=run)


def is_loopback(host: str) -> bool:
    if host in LOCAL_HOSTS:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check(args: argparse.Namespace) -> None:
    if not is_loopback(args.host) and not args.token:
        raise BadInputError(
            f"--host {args.host} makes the console reachable from other machines; give "
            "--token TOKEN (then every API call needs 'Authorization: Bearer TOKEN'), or "
            "bind the loopback (--host 127.0.0.1)"
        )
    if not 0 < args.port < 65536:
        raise BadInputError(f"--port must be 1..65535, found {args.port}")
    if args.pace < 0:
        raise BadInputError(f"--pace must be >= 0 (0: as fast as it computes), found {args.pace}")
    if args.max_upload < 1024:
        raise BadInputError(f"--max-upload must be at least 1024 bytes, found {args.max_upload}")


def run(args: argparse.Namespace) -> int:
    check(args)
    import uvicorn  # imported here: the other commands need no web server

    from planner.console import Settings, create_app

    pace = args.pace or None
    settings = Settings(
        args.runs, args.token, args.scenario, args.max_upload, args.fleet_backend, pace
    )
    app = create_app(settings)  # a bad SCENARIO is refused here, before binding
    fragment = f"#token={args.token}" if args.token else ""
    say(f"skillplan console on http://{args.host}:{args.port}/{fragment}  (Ctrl-C stops it)")
    # open event streams (a page's orders) do not end by themselves: cut them on shutdown
    uvicorn.run(
        app,
        host=args.host,
        port=args.port,
        log_level="warning",
        timeout_graceful_shutdown=SHUTDOWN_S,
    )
    return EXIT_OK
