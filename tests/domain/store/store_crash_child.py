"""A run that the crash tests kill: ``python store_crash_child.py STORE N MODE``.

MODE ``steps``: commit ``moved_world(k)`` as steps k = last+1 .. N, printing each step number
once commit() has returned. MODE ``mid-commit``: begin one commit of a large world with a tiny
page cache, so pages spill to the file, then SIGKILL this process inside the transaction.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import sys
import time
from pathlib import Path

from store_fixtures import moved_world

import domain.store.world_store
from domain.store.journal import JournalEntry
from domain.store.world_store import WorldStore
from domain.world.entities import OnSurface, WorldObject
from domain.world.pose import Pose


def entry(step: int) -> JournalEntry:
    now = time.time()
    return JournalEntry("shuttle", {"step": step}, "succeeded", now, now, {"note": "x" * step})


def run_steps(store: WorldStore, n: int) -> None:
    for step in range(store.last_step() + 1, n + 1):
        assert store.commit(moved_world(step), entry(step)) == step
        print(step, flush=True)


def die_mid_commit(store: WorldStore) -> None:
    world = store.world()
    for i in range(3000):
        local = OnSurface("warehouse_table", Pose.from_xyz_yaw(0.5, 0.4, 0.05 + i))
        world.add_object(WorldObject(f"extra{i}", f"extra {i}", "box", (0.1,) * 3, 1.0, local))

    def killed(conn: sqlite3.Connection, step: int, journal_entry: JournalEntry) -> None:
        conn.execute("PRAGMA cache_size=1")
        conn.execute("UPDATE worlds SET world = world WHERE step = ?", (step,))
        print("in-transaction", flush=True)
        os.kill(os.getpid(), signal.SIGKILL)

    store._conn().execute("PRAGMA cache_size=1")
    domain.store.world_store._append = killed
    store.commit(world, entry(store.last_step() + 1))


def main() -> None:
    path, n, mode = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    store = WorldStore.open(path)
    if mode == "steps":
        run_steps(store, n)
    else:
        die_mid_commit(store)


if __name__ == "__main__":
    main()
