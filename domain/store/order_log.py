"""The order log of a world store: every state an order of a fleet took, in order.

One table beside the journal, made on first use (a store without orders has none)::

    orders(seq INTEGER PRIMARY KEY, order_id TEXT, state TEXT, record JSON, t_s REAL)

Each row is a whole order as its ``to_json`` gave it after one change (``planner.orders``), so
the last row of an order is its current state; ``t_s``: the fleet's clock at the change [s].
Rows are written in their own transaction, as the journal's (``synchronous=FULL``: on disk
when the write returns), so a fleet killed with ``kill -9`` finds every order it accepted.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Mapping
from typing import Any

TABLE = """
CREATE TABLE IF NOT EXISTS orders (
    seq INTEGER PRIMARY KEY CHECK (seq >= 0),
    order_id TEXT NOT NULL CHECK (order_id <> ''),
    state TEXT NOT NULL CHECK (state <> ''),
    record TEXT NOT NULL,
    t_s REAL NOT NULL
)
"""


def append(conn: sqlite3.Connection, record: Mapping[str, Any], t_s: float) -> int:
    """Append ``record`` (an order's JSON, with ``id`` and ``state``) inside the caller's
    transaction; returns its sequence number (0, 1, ...)."""
    conn.execute(TABLE)
    row = conn.execute("SELECT max(seq) FROM orders").fetchone()
    seq = 0 if row[0] is None else int(row[0]) + 1
    text = json.dumps(dict(record), allow_nan=False, ensure_ascii=False)
    values = (seq, str(record["id"]), str(record["state"]), text, float(t_s))
    conn.execute(
        "INSERT INTO orders (seq, order_id, state, record, t_s) VALUES (?, ?, ?, ?, ?)", values
    )
    return seq


def read(conn: sqlite3.Connection) -> list[tuple[int, dict[str, Any], float]]:
    """Every row as (seq, record, t_s), in order; empty when the store has no order log."""
    found = conn.execute(
        "SELECT name FROM sqlite_master WHERE type = 'table' AND name = 'orders'"
    ).fetchone()
    if found is None:
        return []
    rows = conn.execute("SELECT seq, record, t_s FROM orders ORDER BY seq").fetchall()
    return [(int(s), dict(json.loads(r)), float(t)) for s, r, t in rows]
