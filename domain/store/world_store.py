"""The world store: the current world and a journal of skills, committed together.

After every skill the executor calls :meth:`WorldStore.commit` with the new world and one
:class:`JournalEntry`; both land in ONE SQLite transaction (``synchronous=FULL``, rollback
journal), so a crash, even ``kill -9``, leaves either the state before the step or the state after
it, never half of it, and a commit that returned is on disk. A run resumes from
:meth:`WorldStore.world` and :meth:`WorldStore.last_step`. The file layout is in
:mod:`domain.store.sqlite_file`; :meth:`WorldStore.export_json` writes a human-readable world.
"""

from __future__ import annotations

import contextlib
import json
import os
import sqlite3
import threading
import time
from collections.abc import Mapping
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any

from domain.errors import StoreError
from domain.store import order_log, sqlite_file
from domain.store.atomic_file import fsync_dir, new_temp
from domain.store.journal import JournalEntry, JournalRow
from domain.store.json_reader import parse_json
from domain.store.serialize import checked_text, load_world_json, save_world_json, world_from_dict
from domain.world.model import World

__all__ = ["JournalEntry", "JournalRow", "WorldStore"]


def _to_json(value: Any, what: str) -> str:
    if not isinstance(value, Mapping):
        raise StoreError(f"{what}: expected a mapping of JSON values, found {type(value).__name__}")
    try:
        return json.dumps(dict(value), allow_nan=False, ensure_ascii=False)
    except (TypeError, ValueError) as e:
        raise StoreError(f"{what} cannot be saved as JSON: {e}") from e


class WorldStore:
    """An open world store file. Build with :meth:`create` or :meth:`open`; use as a context
    manager or call :meth:`close`. Its writes may come from several threads (a fleet's worker
    commits steps while requests add orders): each transaction runs under one lock."""

    def __init__(self, path: Path, conn: sqlite3.Connection) -> None:
        self.path = path
        self._db: sqlite3.Connection | None = conn
        self._lock = threading.RLock()

    # opening -----------------------------------------------------------------------------------
    @classmethod
    def create(
        cls, path: str | os.PathLike[str], world: World, meta: Mapping[str, Any] | None = None
    ) -> WorldStore:
        """A new store at ``path`` holding ``world`` as step 0. Refuses an existing path."""
        target = Path(path)
        if target.exists():
            raise StoreError(
                f"{target} already exists; open it with WorldStore.open, or choose a new path"
            )
        world_text = checked_text(world, compact=True)
        meta_text = _to_json({} if meta is None else meta, "store meta")
        try:
            fd, tmp = new_temp(target)
        except OSError as e:
            raise StoreError(f"cannot create world store {target}: {e}") from e
        os.close(fd)
        try:
            _initialise(tmp, world_text, meta_text)
            _link_new(tmp, target)
        finally:
            for leftover in (tmp, Path(f"{tmp}-journal")):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(leftover)
        fsync_dir(target.parent)
        return cls.open(target)

    @classmethod
    def open(cls, path: str | os.PathLike[str]) -> WorldStore:
        """Open an existing store after checking, read-only, that it is one of ours, intact and
        of this version. A file that fails a check is never written to."""
        target = Path(path)
        if not target.is_file():
            what = "is not a file" if target.exists() else "does not exist"
            raise StoreError(f"world store {target} {what} (create one with WorldStore.create)")
        sqlite_file.check_header(target)
        try:
            sqlite_file.check_contents(target)
        except sqlite3.OperationalError:  # only raised for a hot journal of a killed commit
            sqlite_file.recover(target)
            sqlite_file.check_contents(target)
        try:
            conn = sqlite3.connect(
                sqlite_file.uri(target, "rw"),
                uri=True,
                isolation_level=None,
                check_same_thread=False,  # serialised by the store's lock
            )
        except sqlite3.Error as e:
            raise StoreError(f"cannot open world store {target} for writing: {e}") from e
        store = cls(target, conn)
        try:
            for pragma in ("journal_mode=DELETE", "synchronous=FULL", "foreign_keys=ON"):
                conn.execute(f"PRAGMA {pragma}")
            store.world()  # the current world must load
        except BaseException as e:
            store.close()
            if isinstance(e, sqlite3.Error):
                raise StoreError(f"cannot open world store {target} for writing: {e}") from e
            raise
        return store

    def close(self) -> None:
        if self._db is not None:
            self._db.close()
            self._db = None

    def __enter__(self) -> WorldStore:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def _conn(self) -> sqlite3.Connection:
        if self._db is None:
            raise StoreError(
                f"world store {self.path} is closed; open it again with WorldStore.open"
            )
        return self._db

    # reading -----------------------------------------------------------------------------------
    def last_step(self) -> int:
        """The last committed step (0 when no skill has been committed yet)."""
        row = self._conn().execute("SELECT max(step) FROM journal").fetchone()
        return 0 if row[0] is None else int(row[0])

    def world(self, step: int | None = None) -> World:
        """The world after ``step`` (default: the current world, after the last step)."""
        step = self.last_step() if step is None else step
        row = self._conn().execute("SELECT world FROM worlds WHERE step = ?", (step,)).fetchone()
        if row is None:
            raise StoreError(f"{self.path} has no step {step}; steps are 0..{self.last_step()}")
        source = f"{self.path} (world after step {step})"
        return world_from_dict(parse_json(row[0], source), source)

    def journal(self) -> list[JournalRow]:
        """Every committed step, in order."""
        query = (
            "SELECT step, skill, args, outcome, detail, started, ended, wall_s"
            " FROM journal ORDER BY step"
        )
        rows = self._conn().execute(query).fetchall()
        return [
            JournalRow(s, k, json.loads(a), o, json.loads(d), t0, t1, w)
            for s, k, a, o, d, t0, t1, w in rows
        ]

    def meta(self) -> dict[str, Any]:
        """The ``meta`` mapping given to :meth:`create`."""
        row = self._conn().execute("SELECT value FROM meta WHERE key = 'user'").fetchone()
        return dict(json.loads(row[0]))

    # writing -----------------------------------------------------------------------------------
    def commit(self, world: World, entry: JournalEntry) -> int:
        """Store ``world`` as the current world and append ``entry`` as the next step, in one
        transaction: on any failure neither is stored. Returns the step number (1, 2, ...)."""
        world_text = checked_text(world, compact=True)
        with self._lock:
            return self._commit(world_text, entry)

    def _commit(self, world_text: str, entry: JournalEntry) -> int:
        conn = self._conn()
        try:
            conn.execute("BEGIN IMMEDIATE")
        except sqlite3.Error as e:
            raise StoreError(f"cannot write to world store {self.path}: {e}") from e
        try:
            step = self.last_step() + 1
            conn.execute("INSERT INTO worlds (step, world) VALUES (?, ?)", (step, world_text))
            _append(conn, step, entry)
            conn.execute("COMMIT")
        except BaseException as e:
            with contextlib.suppress(sqlite3.Error):
                conn.execute("ROLLBACK")
            if isinstance(e, sqlite3.Error):
                raise StoreError(f"commit to {self.path} failed, nothing was stored: {e}") from e
            raise
        return step

    def record_order(self, record: Mapping[str, Any], t_s: float) -> int:
        """Append an order's state (its JSON, with ``id`` and ``state``) to the order log
        (:mod:`domain.store.order_log`) in one transaction, on disk when this returns; ``t_s``:
        the fleet's clock [s]. Returns the row's sequence number (0, 1, ...)."""
        with self._lock:
            conn = self._conn()
            try:
                conn.execute("BEGIN IMMEDIATE")
                seq = order_log.append(conn, record, t_s)
                conn.execute("COMMIT")
            except BaseException as e:
                with contextlib.suppress(sqlite3.Error):
                    conn.execute("ROLLBACK")
                if isinstance(e, sqlite3.Error | ValueError | TypeError):
                    raise StoreError(f"order log of {self.path}: nothing was stored: {e}") from e
                raise
            return seq

    def order_log(self) -> list[tuple[int, dict[str, Any], float]]:
        """The order log's rows as (seq, order JSON, t_s), in order (empty: no orders)."""
        with self._lock:
            return order_log.read(self._conn())

    def export_json(self, path: str | os.PathLike[str], step: int | None = None) -> None:
        """Save the world after ``step`` (default: current) as human-readable JSON, atomically."""
        save_world_json(self.world(step), path)

    def import_json(self, path: str | os.PathLike[str]) -> int:
        """Make a previously saved world (JSON) the current world, as a new journalled step
        (skill ``import_json``); earlier steps stay in the store. Returns the step number."""
        world = load_world_json(path)
        now = time.time()
        entry = JournalEntry("import_json", {"path": str(path)}, "imported", now, now)
        return self.commit(world, entry)


def _append(conn: sqlite3.Connection, step: int, entry: JournalEntry) -> None:
    args = _to_json(entry.args, f"journal entry {entry.skill!r} args")
    detail = _to_json(entry.detail, f"journal entry {entry.skill!r} detail")
    values = (step, entry.skill, args, entry.outcome, detail)
    conn.execute(
        "INSERT INTO journal (step, skill, args, outcome, detail, started, ended, wall_s)"
        " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
        (*values, entry.started, entry.ended, entry.duration),
    )


def _initialise(tmp: Path, world_text: str, meta_text: str) -> None:
    """Write schema, meta and step 0 into the empty file ``tmp``."""
    created = datetime.now(UTC).isoformat(timespec="seconds")
    rows = [
        ("format", sqlite_file.FORMAT),
        ("version", str(sqlite_file.VERSION)),
        ("created", created),
        ("user", meta_text),
    ]
    try:
        conn = sqlite3.connect(tmp, isolation_level=None)
        try:
            conn.execute("PRAGMA synchronous=FULL")
            conn.execute(f"PRAGMA application_id={sqlite_file.APPLICATION_ID}")
            conn.execute(f"PRAGMA user_version={sqlite_file.VERSION}")
            conn.execute("BEGIN")
            for statement in sqlite_file.SCHEMA.split(";"):
                if statement.strip():
                    conn.execute(statement)
            conn.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", rows)
            conn.execute("INSERT INTO worlds (step, world) VALUES (0, ?)", (world_text,))
            conn.execute("COMMIT")
        finally:
            conn.close()
    except sqlite3.Error as e:
        raise StoreError(f"cannot create world store in {tmp.parent}: {e}") from e


def _link_new(tmp: Path, target: Path) -> None:
    """Give the finished file its name without ever replacing a file that appeared meanwhile."""
    try:
        os.link(tmp, target)
    except FileExistsError as e:
        raise StoreError(f"{target} already exists; open it with WorldStore.open") from e
    except OSError:  # no hard links on this file system
        if target.exists():
            raise StoreError(f"{target} already exists; open it with WorldStore.open") from None
        os.replace(tmp, target)
