"""domain.store.world_store: the world and one journal row per skill, committed in one transaction."""

from __future__ import annotations

import json
import os
import random
import sqlite3
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from store_fixtures import moved_world, rotor_world, sha256, side_files

import domain.store.world_store
from domain.errors import StoreError
from domain.store.serialize import load_world_json, save_world_json
from domain.store.sqlite_file import APPLICATION_ID
from domain.store.world_store import JournalEntry, JournalRow, WorldStore
from domain.world.pose import Pose


def entry(skill: str = "pick", **args: object) -> JournalEntry:
    return JournalEntry(skill, args, "succeeded", 100.0, 101.5, {"why": "ok"})


@pytest.fixture
def store_path(tmp_path: Path) -> Path:
    path = tmp_path / "run.db"
    WorldStore.create(path, rotor_world(), {"goal": "box1 on rotor press table"}).close()
    return path


# creating and reading ---------------------------------------------------------------------------
def test_create_then_open_gives_back_the_world_and_meta(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        assert store.world() == rotor_world()
        assert store.meta() == {"goal": "box1 on rotor press table"}
        assert store.last_step() == 0
        assert store.journal() == []


def test_create_refuses_an_existing_file_and_leaves_it_unchanged(store_path: Path) -> None:
    before = sha256(store_path)
    with pytest.raises(StoreError, match="already exists"):
        WorldStore.create(store_path, moved_world(3), {})
    assert sha256(store_path) == before
    assert sorted(os.listdir(store_path.parent)) == ["run.db"]


def test_create_refuses_meta_that_is_not_json(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="store meta cannot be saved as JSON"):
        WorldStore.create(tmp_path / "s.db", rotor_world(), {"when": object()})
    assert os.listdir(tmp_path) == []


def test_commit_numbers_steps_from_one_and_the_journal_reads_them_back(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        args = {"obj": "box1", "at": [1, 2]}
        assert store.commit(moved_world(1), entry("pick", obj="box1", at=(1, 2))) == 1
        wall = JournalEntry("place", {"obj": "box1"}, "failed", 200.0, 203.0, wall_s=2.5)
        assert store.commit(moved_world(2), wall) == 2
        assert store.last_step() == 2
        assert store.world() == moved_world(2)
        assert store.journal() == [
            JournalRow(1, "pick", args, "succeeded", {"why": "ok"}, 100.0, 101.5, 1.5),
            JournalRow(2, "place", {"obj": "box1"}, "failed", {}, 200.0, 203.0, 2.5),
        ]


def test_every_step_keeps_its_world(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        for k in range(1, 5):
            store.commit(moved_world(k), entry(step=k))
        assert [store.world(k) for k in range(5)] == [moved_world(k) for k in range(5)]
        with pytest.raises(StoreError, match=r"has no step 9; steps are 0\.\.4"):
            store.world(9)


def test_commit_survives_close_and_reopen(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        store.commit(moved_world(1), entry())
    with WorldStore.open(store_path) as store:
        assert store.world() == moved_world(1)
        assert [r.step for r in store.journal()] == [1]


def test_journal_entry_refuses_bad_values() -> None:
    with pytest.raises(StoreError, match="skill: expected a non-empty string"):
        JournalEntry("", {}, "succeeded", 0.0, 1.0)
    with pytest.raises(StoreError, match="must be >= 0"):
        JournalEntry("pick", {}, "succeeded", 5.0, 1.0)
    with pytest.raises(StoreError, match="finite"):
        JournalEntry("pick", {}, "succeeded", float("nan"), 1.0)


def test_closed_store_refuses_use(store_path: Path) -> None:
    store = WorldStore.open(store_path)
    store.close()
    store.close()
    with pytest.raises(StoreError, match="is closed"):
        store.world()


# all or nothing ---------------------------------------------------------------------------------
def _unchanged(path: Path, step: int) -> None:
    with WorldStore.open(path) as store:
        assert store.last_step() == step
        assert store.world() == moved_world(step)
        assert [r.step for r in store.journal()] == list(range(1, step + 1))


def test_commit_is_all_or_nothing_when_args_cannot_be_serialised(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        store.commit(moved_world(1), entry())
        with pytest.raises(StoreError, match="'pick' args cannot be saved as JSON"):
            store.commit(moved_world(2), entry(obj=object()))
        assert store.world() == moved_world(1)
        assert store.commit(moved_world(2), entry()) == 2  # the store is still usable
    _unchanged(store_path, 2)


def test_commit_is_all_or_nothing_when_it_fails_after_writing_the_world(
    store_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def fail(conn: sqlite3.Connection, step: int, e: JournalEntry) -> None:
        row = conn.execute("SELECT count(*) FROM worlds WHERE step = ?", (step,)).fetchone()
        assert row == (1,)  # the world row is already written inside the transaction
        raise KeyboardInterrupt

    with WorldStore.open(store_path) as store:
        monkeypatch.setattr(domain.store.world_store, "_append", fail)
        with pytest.raises(KeyboardInterrupt):
            store.commit(moved_world(1), entry())
        assert store.world() == moved_world(0)
    _unchanged(store_path, 0)


def test_commit_is_all_or_nothing_when_the_database_refuses_the_row(
    store_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    original = domain.store.world_store._append

    def negative_duration(conn: sqlite3.Connection, step: int, e: JournalEntry) -> None:
        object.__setattr__(e, "wall_s", -1.0)  # slips past JournalEntry's own check
        original(conn, step, e)

    with WorldStore.open(store_path) as store:
        monkeypatch.setattr(domain.store.world_store, "_append", negative_duration)
        with pytest.raises(StoreError, match=r"nothing was stored.*CHECK constraint"):
            store.commit(moved_world(1), entry())
    _unchanged(store_path, 0)


def test_commit_refuses_a_world_that_would_not_load_back(store_path: Path) -> None:
    broken = moved_world(2)
    assert broken.objects_on("platform")
    del broken.surfaces["platform"]
    with WorldStore.open(store_path) as store, pytest.raises(StoreError, match="would not load"):
        store.commit(broken, entry())
    _unchanged(store_path, 0)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2), st.sampled_from(["warehouse_table", "platform"]))))
def test_object_ids_are_never_lost_or_duplicated_across_commits(
    moves: list[tuple[int, str]],
) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "s.db"
        world = rotor_world()
        ids = sorted(world.objects)
        with WorldStore.create(path, world, {}) as store:
            for k, (index, surface) in enumerate(moves):
                oid = ids[index]
                if world.held_by("little_helper") is None:
                    world.grasp(oid, "little_helper", Pose.from_xyz_yaw(0, 0, 0.1))
                else:
                    world.put_on_at(world.held_by("little_helper").id, surface, 0.2, 0.2, k)
                store.commit(world, entry(step=k))
        with WorldStore.open(path) as store:
            for step in range(store.last_step() + 1):
                assert sorted(store.world(step).objects) == ids
            assert store.world() == world


# export / import --------------------------------------------------------------------------------
def test_export_json_writes_the_current_or_a_past_world_readably(
    store_path: Path, tmp_path: Path
) -> None:
    with WorldStore.open(store_path) as store:
        store.commit(moved_world(1), entry())
        store.export_json(tmp_path / "now.json")
        store.export_json(tmp_path / "start.json", step=0)
    assert load_world_json(tmp_path / "now.json") == moved_world(1)
    assert load_world_json(tmp_path / "start.json") == moved_world(0)
    assert json.loads((tmp_path / "now.json").read_text())["format"] == "skillplan-world"


def test_import_json_makes_a_saved_world_current_as_a_journalled_step(
    store_path: Path, tmp_path: Path
) -> None:
    save_world_json(moved_world(5), tmp_path / "saved.json")
    with WorldStore.open(store_path) as store:
        store.commit(moved_world(1), entry())
        assert store.import_json(tmp_path / "saved.json") == 2
        assert store.world() == moved_world(5)
        assert store.world(1) == moved_world(1)
        last = store.journal()[-1]
        assert (last.skill, last.args) == ("import_json", {"path": str(tmp_path / "saved.json")})


# refusing other files, never touching them ------------------------------------------------------
def _refused(path: Path, match: str) -> None:
    before = sha256(path)
    sides = side_files(path)
    with pytest.raises(StoreError, match=match):
        WorldStore.open(path)
    assert sha256(path) == before
    assert side_files(path) == sides


def test_open_refuses_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="does not exist"):
        WorldStore.open(tmp_path / "none.db")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("size", [0, 10, 4096, 50_000])
def test_open_refuses_random_bytes_and_leaves_them_unchanged(tmp_path: Path, size: int) -> None:
    path = tmp_path / "noise.db"
    path.write_bytes(random.Random(size).randbytes(size))
    _refused(path, "not an SQLite database")


def test_open_refuses_a_saved_json_world_with_a_hint(tmp_path: Path) -> None:
    save_world_json(rotor_world(), tmp_path / "w.json")
    _refused(tmp_path / "w.json", "looks like JSON.*load_world_json")


@pytest.mark.parametrize("keep", [50, 100, 0.5, 0.9])
def test_open_refuses_a_truncated_store_and_leaves_it_unchanged(
    store_path: Path, keep: float
) -> None:
    with WorldStore.open(store_path) as store:
        for k in range(1, 30):
            store.commit(moved_world(k), entry(step=k))
    data = store_path.read_bytes()
    store_path.write_bytes(data[: int(keep * len(data)) if keep < 1 else int(keep)])
    _refused(store_path, "not an SQLite database|truncated")


def test_open_refuses_a_store_with_garbled_pages_and_leaves_it_unchanged(
    store_path: Path,
) -> None:
    with WorldStore.open(store_path) as store:
        for k in range(1, 30):
            store.commit(moved_world(k), entry(step=k))
    data = bytearray(store_path.read_bytes())
    data[100:] = random.Random(1).randbytes(len(data) - 100)
    store_path.write_bytes(bytes(data))
    _refused(store_path, "corrupt skillplan world store")


def test_open_refuses_foreign_sqlite_database_and_leaves_it_unchanged(tmp_path: Path) -> None:
    path = tmp_path / "other.db"
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT)")
        conn.execute("INSERT INTO meta VALUES ('format', 'skillplan-store')")
    conn.close()
    _refused(path, r"another application \(application_id 0x00000000\)")


def test_open_refuses_foreign_wal_database_and_leaves_it_unchanged(tmp_path: Path) -> None:
    path = tmp_path / "other.db"
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA journal_mode=WAL")
    conn.execute("CREATE TABLE t (x)")
    conn.commit()
    conn.close()
    _refused(path, "another application")


def _edit_raw(path: Path, *statements: str) -> None:
    conn = sqlite3.connect(path, isolation_level=None)
    for s in statements:
        conn.execute(s)
    conn.close()


def test_open_refuses_a_newer_version_and_leaves_it_unchanged(store_path: Path) -> None:
    _edit_raw(store_path, "PRAGMA user_version = 2")
    _refused(store_path, "version 2, newer than this skillplan reads.*upgrade skillplan")


def test_open_refuses_an_older_version(store_path: Path) -> None:
    _edit_raw(store_path, "PRAGMA user_version = 0")
    _refused(store_path, "unsupported version 0")


def test_open_refuses_meta_of_another_version(store_path: Path) -> None:
    _edit_raw(store_path, "UPDATE meta SET value = '7' WHERE key = 'version'")
    _refused(store_path, "version 7, newer")


@pytest.mark.parametrize(
    ("statement", "match"),
    [
        ("DROP TABLE journal", "table 'journal' has columns none"),
        ("UPDATE meta SET value = 'x' WHERE key = 'format'", "meta format is 'x'"),
        ("DELETE FROM worlds WHERE step = 0", "world versions are not steps 0..n"),
        ("UPDATE worlds SET world = '{\"format\": 1}'", r"world after step 0.*not a skillplan"),
    ],
)
def test_open_refuses_a_store_whose_contents_break_the_schema(
    store_path: Path, statement: str, match: str
) -> None:
    _edit_raw(store_path, statement)
    _refused(store_path, match)


def test_open_refuses_a_journal_out_of_step_with_the_worlds(store_path: Path) -> None:
    with WorldStore.open(store_path) as store:
        store.commit(moved_world(1), entry())
    _edit_raw(store_path, "PRAGMA foreign_keys = OFF", "DELETE FROM journal")
    _refused(store_path, "journal steps")


def test_application_id_marks_the_file_as_ours(store_path: Path) -> None:
    conn = sqlite3.connect(f"{store_path.as_uri()}?mode=ro", uri=True)
    assert conn.execute("PRAGMA application_id").fetchone() == (APPLICATION_ID,)
    conn.close()
