"""`skillplan order add|list|cancel --server URL [--token T]`: orders for the fleet of a
running `skillplan serve`, over its JSON API (/api/orders).

    skillplan order add "box1 on press table" --priority 2 --server http://127.0.0.1:8765
    skillplan order list --server http://127.0.0.1:8765
    skillplan order cancel o3 --server http://127.0.0.1:8765

An order's life: queued -> planned (with its ETA) -> running -> done | failed (reason) |
cancelled (where a held object was put down). Times are on the fleet's clock [s].
"""

from __future__ import annotations

import argparse
import json
import os
import urllib.error
import urllib.parse
import urllib.request
from typing import Any

from domain.errors import BadInputError, SkillplanError
from planner.cli.common import EXIT_OK, add_json, command, emit_json

EXIT_REFUSED, EXIT_CONFLICT, EXIT_DOWN, EXIT_TOKEN = 2, 3, 4, 5
EPILOG = (
    "exit codes: 0 success, 2 bad input or the order refused (the reason on stderr), 3 not "
    "possible now (the order is finished already, or a run has the floor), 4 the server does "
    "not answer, 5 the server wants a token (--token, or SKILLPLAN_TOKEN) or refused it"
)
TIMEOUT_S = 30.0


class OrderCommandError(SkillplanError):
    """What the server (or its absence) said, with the exit code that goes with it."""

    def __init__(self, message: str, exit_code: int) -> None:
        super().__init__(message)
        self.exit_code = exit_code


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "order", "orders for the fleet of a running `skillplan serve`", __doc__)
    p.epilog = EPILOG
    verbs = p.add_subparsers(dest="verb", metavar="VERB", required=True)
    add = verbs.add_parser("add", help="give an order", epilog=EPILOG)
    add.add_argument("goal", metavar="GOAL", help='the goal, e.g. "box1 on press table"')
    add.add_argument("--priority", type=int, default=0, help="higher first (default 0)")
    add.add_argument("--robot", metavar="NAME", help="only this robot acts for it")
    add.add_argument(
        "--deadline", type=float, metavar="S", help="finish within S seconds of the fleet's clock"
    )
    lister = verbs.add_parser("list", help="every order with its state and ETA", epilog=EPILOG)
    cancel = verbs.add_parser("cancel", help="cancel an order", epilog=EPILOG)
    cancel.add_argument("id", metavar="ID", help="the order's id, e.g. o3")
    for q in (add, lister, cancel):
        _add_server(q)
        add_json(q)
    p.set_defaults(run=run)


def _add_server(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--server", required=True, metavar="URL", help="the console, e.g. http://127.0.0.1:8765"
    )
    p.add_argument(
        "--token",
        metavar="T",
        default=os.environ.get("SKILLPLAN_TOKEN"),
        help="the token `skillplan serve --token` was given (default $SKILLPLAN_TOKEN)",
    )


def run(args: argparse.Namespace) -> int:
    if args.verb == "add":
        body = {"goal": args.goal, "priority": args.priority, "robot": args.robot}
        body["deadline_s"] = args.deadline
        order = call(args, "POST", "/api/orders", body)
        _show(args, order, f"order {order['id']} taken ({order['state']})")
    elif args.verb == "list":
        data = call(args, "GET", "/api/orders")
        if args.json:
            emit_json(data)
        else:
            print(f"{data['scenario']} fleet ({data['backend']}), clock {data['now_s']:.1f} s")
            for o in data["orders"]:
                print(line(o, data["now_s"]))
            if not data["orders"]:
                print("no orders yet")
    else:
        order = call(args, "DELETE", f"/api/orders/{urllib.parse.quote(args.id, safe='')}")
        where = f"; {order['put_down']}" if order.get("put_down") else ""
        _show(args, order, f"order {order['id']} cancelled{where}")
    return EXIT_OK


def _show(args: argparse.Namespace, order: dict[str, Any], text: str) -> None:
    if args.json:
        emit_json(order)
    else:
        print(text)


def line(o: dict[str, Any], now_s: float) -> str:
    """One order as `order list` prints it."""
    eta = o.get("eta_s")
    when = f"ETA in {max(eta - now_s, 0):.0f} s" if eta is not None and o["state"] in (
        "planned", "running"
    ) else ""  # fmt: skip
    why = o.get("reason") or ""
    extra = "; ".join(x for x in (when, why, o.get("put_down") or "") if x)
    return f"{o['id']:>5}  {o['state']:<9}  p{o.get('priority', 0):<3} {o['goal']}" + (
        f"  ({extra})" if extra else ""
    )


def call(args: argparse.Namespace, method: str, path: str, body: Any = None) -> Any:
    """The server's JSON answer; OrderCommandError with its message (and exit code) else."""
    base = args.server.rstrip("/")
    if urllib.parse.urlsplit(base).scheme not in ("http", "https"):
        raise BadInputError(f"--server {args.server!r}: give the console's URL, http://HOST:PORT")
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(base + path, data=data, method=method)
    request.add_header("Accept", "application/json")
    if data is not None:
        request.add_header("Content-Type", "application/json")
    if args.token:
        request.add_header("Authorization", f"Bearer {args.token}")
    try:
        with urllib.request.urlopen(request, timeout=TIMEOUT_S) as answer:
            return json.load(answer)
    except urllib.error.HTTPError as e:
        raise _refused(e, args) from None
    except (urllib.error.URLError, OSError) as e:
        why = getattr(e, "reason", e)
        raise OrderCommandError(
            f"the server at {base} does not answer ({why}); is `skillplan serve` running "
            "there? Start it, or give --server the URL it printed",
            EXIT_DOWN,
        ) from None


def _refused(e: urllib.error.HTTPError, args: argparse.Namespace) -> OrderCommandError:
    try:
        body = json.loads(e.read().decode() or "{}")
    except ValueError:
        body = None
    sent = body.get("detail") if isinstance(body, dict) else None
    detail = e.reason if sent is None else sent
    if e.code == 401:
        said = "refused the token given" if args.token else "wants a token"
        return OrderCommandError(
            f"the server {said}: pass the token `skillplan serve --token` was started with "
            "(--token T or SKILLPLAN_TOKEN)",
            EXIT_TOKEN,
        )
    code = EXIT_CONFLICT if e.code == 409 else EXIT_REFUSED
    return OrderCommandError(str(detail), code)
