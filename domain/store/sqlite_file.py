"""The SQLite file behind a :class:`~domain.store.world_store.WorldStore`: its schema, and the checks that a
file is one, made without ever writing to a file that is not.

Schema (``PRAGMA application_id = 0x534B504C`` "SKPL", ``PRAGMA user_version = 1``)::

    meta(key TEXT PRIMARY KEY, value TEXT)   format, version, created (ISO 8601), user (JSON)
    worlds(step INTEGER PRIMARY KEY, world TEXT)   the whole world after each step, as the
                                                   compact JSON of domain.store.serialize; step 0 is
                                                   the world the store was created with
    journal(step INTEGER PRIMARY KEY REFERENCES worlds, skill, args JSON, outcome, detail JSON,
            started REAL, ended REAL [Unix s], wall_s REAL [s])

Invariant: worlds holds steps 0..n and journal steps 1..n, with no gaps.
"""

from __future__ import annotations

import sqlite3
import struct
from pathlib import Path

from domain.errors import StoreError

APPLICATION_ID = 0x534B504C  # "SKPL"
FORMAT = "skillplan-store"
VERSION = 1
SQLITE_MAGIC = b"SQLite format 3\x00"
READONLY_ROLLBACK = 776  # SQLITE_READONLY_ROLLBACK: a hot journal needs rolling back first

SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE worlds (
    step INTEGER PRIMARY KEY CHECK (step >= 0),
    world TEXT NOT NULL
);
CREATE TABLE journal (
    step INTEGER PRIMARY KEY REFERENCES worlds (step) CHECK (step >= 1),
    skill TEXT NOT NULL CHECK (skill <> ''),
    args TEXT NOT NULL,
    outcome TEXT NOT NULL CHECK (outcome <> ''),
    detail TEXT NOT NULL,
    started REAL NOT NULL,
    ended REAL NOT NULL,
    wall_s REAL NOT NULL CHECK (wall_s >= 0)
);
"""

COLUMNS = {
    "meta": ("key", "value"),
    "worlds": ("step", "world"),
    "journal": ("step", "skill", "args", "outcome", "detail", "started", "ended", "wall_s"),
}


def uri(path: Path, mode: str) -> str:
    """An SQLite URI for ``path``; ``mode`` is ``ro`` or ``rw`` (never creates a file)."""
    return f"{path.resolve().as_uri()}?mode={mode}"


def _not_sqlite(path: Path, head: bytes) -> StoreError:
    hint = ""
    if head.lstrip()[:1] in (b"{", b"["):
        hint = " It looks like JSON: a saved world is loaded with load_world_json or import_json."
    return StoreError(
        f"{path} is not a skillplan world store: it is not an SQLite database "
        f"(corrupt, or another kind of file).{hint}"
    )


def check_header(path: Path) -> None:
    """Check the 100-byte SQLite header: magic, application id, version, size (no SQLite call)."""
    try:
        with path.open("rb") as f:
            head = f.read(100)
        size = path.stat().st_size
    except OSError as e:
        raise StoreError(f"cannot read world store {path}: {e.strerror or e}") from e
    if len(head) < 100 or not head.startswith(SQLITE_MAGIC):
        raise _not_sqlite(path, head)
    (user_version,) = struct.unpack(">i", head[60:64])
    (app_id,) = struct.unpack(">I", head[68:72])
    if app_id != APPLICATION_ID:
        raise StoreError(
            f"{path} is an SQLite database of another application (application_id "
            f"{app_id:#010x}), not a skillplan world store; it was left unchanged"
        )
    _check_version(path, user_version)
    _check_size(path, head, size)


def _check_version(path: Path, version: int) -> None:
    if version > VERSION:
        raise StoreError(
            f"{path} is a skillplan world store of version {version}, newer than this skillplan "
            f"reads (version {VERSION}); upgrade skillplan to open it"
        )
    if version != VERSION:
        raise StoreError(
            f"{path} is a skillplan world store of unsupported version {version}; "
            f"this skillplan reads version {VERSION}"
        )


def _check_size(path: Path, head: bytes, size: int) -> None:
    """Refuse a file shorter than its header says, unless a journal may still restore it."""
    if Path(f"{path}-journal").exists() or Path(f"{path}-wal").exists():
        return
    (page_size,) = struct.unpack(">H", head[16:18])
    page_size = 65536 if page_size == 1 else page_size
    changes, pages, valid_for = (struct.unpack(">I", head[o : o + 4])[0] for o in (24, 28, 92))
    if changes == valid_for and size < pages * page_size:
        raise StoreError(
            f"{path} is truncated: its header declares {pages} pages of {page_size} bytes "
            f"({pages * page_size} bytes) but the file has {size} bytes. Restore it from a "
            "backup, or start again from an exported world (import_json)"
        )


def _corrupt(path: Path, why: str) -> StoreError:
    return StoreError(f"{path} is a corrupt skillplan world store: {why}; it was left unchanged")


def check_contents(path: Path) -> None:
    """Open read-only and check integrity, schema, meta and the steps invariant."""
    try:
        conn = sqlite3.connect(uri(path, "ro"), uri=True)
    except sqlite3.Error as e:
        raise StoreError(f"cannot open world store {path}: {e}") from e
    try:
        _check_integrity(path, conn)
        _check_schema(path, conn)
        _check_meta(path, conn)
        _check_steps(path, conn)
    except sqlite3.OperationalError as e:
        if getattr(e, "sqlite_errorcode", None) == READONLY_ROLLBACK:
            raise
        raise _corrupt(path, str(e)) from e
    except sqlite3.DatabaseError as e:
        raise _corrupt(path, str(e)) from e
    finally:
        conn.close()


def recover(path: Path) -> None:
    """Roll back an interrupted transaction (hot journal) in our own store by reading it once
    through a writable connection, as SQLite does on its first access."""
    try:
        conn = sqlite3.connect(uri(path, "rw"), uri=True)
        try:
            conn.execute("SELECT count(*) FROM sqlite_master").fetchone()
        finally:
            conn.close()
    except sqlite3.Error as e:
        raise _corrupt(path, f"an interrupted commit could not be rolled back: {e}") from e


def _check_integrity(path: Path, conn: sqlite3.Connection) -> None:
    rows = [r[0] for r in conn.execute("PRAGMA quick_check").fetchall()]
    if rows != ["ok"]:
        raise _corrupt(path, "; ".join(str(r) for r in rows[:3]))


def _check_schema(path: Path, conn: sqlite3.Connection) -> None:
    for table, expected in COLUMNS.items():
        found = tuple(r[1] for r in conn.execute(f"PRAGMA table_info({table})").fetchall())
        if found != expected:
            raise _corrupt(
                path, f"table {table!r} has columns {found or 'none'}, expected {expected}"
            )


def _check_meta(path: Path, conn: sqlite3.Connection) -> None:
    meta = dict(conn.execute("SELECT key, value FROM meta").fetchall())
    if meta.get("format") != FORMAT:
        raise _corrupt(path, f"meta format is {meta.get('format')!r}, expected {FORMAT!r}")
    if meta.get("version") != str(VERSION):
        version = str(meta.get("version"))
        _check_version(path, int(version) if version.isdigit() else -1)
    if "user" not in meta:
        raise _corrupt(path, "meta has no 'user' row")


def _check_steps(path: Path, conn: sqlite3.Connection) -> None:
    worlds = conn.execute("SELECT count(*), min(step), max(step) FROM worlds").fetchone()
    journal = conn.execute("SELECT count(*), min(step), max(step) FROM journal").fetchone()
    n = worlds[0] - 1
    if n < 0 or tuple(worlds) != (n + 1, 0, n):
        raise _corrupt(path, f"world versions are not steps 0..n (found {tuple(worlds)})")
    expected = (n, 1, n) if n else (0, None, None)
    if tuple(journal) != expected:
        raise _corrupt(path, f"journal steps {tuple(journal)} do not match world steps 0..{n}")
