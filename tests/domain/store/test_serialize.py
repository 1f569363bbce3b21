"""domain.store.serialize: World <-> human-readable, versioned, validated JSON."""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from store_fixtures import rotor_world, sha256, worlds

from domain.errors import StoreError
from domain.store.serialize import (
    dumps_world,
    load_world_json,
    loads_world,
    save_world_json,
    world_from_dict,
    world_to_dict,
)
from domain.world.model import World
from domain.world.pose import Pose


def _same(a: World, b: World) -> None:
    """Equal worlds, including what World.__eq__ leaves out (name, robots' tool frames)."""
    assert a == b
    assert a.name == b.name
    assert {r.id: r.tool for r in a.robots.values()} == {r.id: r.tool for r in b.robots.values()}
    assert list(a.objects) == list(b.objects)


# round trip -------------------------------------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(worlds())
def test_round_trip_through_dict_and_text_is_exact_for_any_world(world: World) -> None:
    _same(world_from_dict(world_to_dict(world)), world)
    _same(loads_world(dumps_world(world)), world)
    _same(loads_world(dumps_world(world, compact=True)), world)


@settings(max_examples=50, deadline=None)
@given(worlds())
def test_text_is_a_fixed_point_of_load_then_dump(world: World) -> None:
    text = dumps_world(world)
    assert dumps_world(loads_world(text)) == text
    assert json.loads(text) == world_to_dict(world)


def test_rotor_press_round_trips_through_a_file(tmp_path: Path) -> None:
    world = rotor_world()
    world.grasp("box1", "little_helper", Pose.from_xyz_yaw(0, 0, 0.12, 0.3))
    world.set_tool("little_helper", Pose.from_xyz_yaw(1.0, 3.0, 0.9))
    save_world_json(world, tmp_path / "w.json")
    _same(load_world_json(tmp_path / "w.json"), world)


# human-readable ---------------------------------------------------------------------------------
def test_saved_file_is_indented_json_with_format_marker_first(tmp_path: Path) -> None:
    save_world_json(rotor_world(), tmp_path / "w.json")
    text = (tmp_path / "w.json").read_text(encoding="utf-8")
    lines = text.splitlines()
    assert lines[:3] == ["{", '  "format": "skillplan-world",', '  "version": 1,']
    assert text.endswith("}\n")
    assert '"floor": [8.0, 6.0]' in text  # number arrays stay on one line
    assert max(len(line) for line in lines) <= 100


def test_keys_are_in_a_stable_documented_order() -> None:
    d = world_to_dict(rotor_world())
    assert list(d) == [
        "format",
        "version",
        "name",
        "floor",
        "stations",
        "robots",
        "surfaces",
        "obstacles",
        "objects",
    ]
    assert list(d["objects"][0]) == ["id", "label", "kind", "size", "mass", "location"]
    assert list(d["robots"][0]) == [
        "id",
        "label",
        "model",
        "capabilities",
        "pose",
        "station",
        "tool",
    ]
    assert dumps_world(rotor_world()) == dumps_world(rotor_world())


def test_poses_and_locations_are_clearly_named() -> None:
    world = rotor_world()
    world.grasp("box2", "little_helper", Pose.from_xyz_yaw(0, 0, 0.1))
    objects = {o["id"]: o for o in world_to_dict(world)["objects"]}
    assert objects["box1"]["location"] == {
        "on": "warehouse_table",
        "at": {"xyz": [0.6, 0.2, 0.05], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]},
    }
    assert objects["box2"]["location"] == {
        "held_by": "little_helper",
        "grasp": {"xyz": [0.0, 0.0, 0.1], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]},
    }


def test_hand_edited_unnormalised_quaternion_is_normalised() -> None:
    d = world_to_dict(rotor_world())
    d["stations"][0]["pose"]["quat_wxyz"] = [1, 0, 0, 1]
    pose = world_from_dict(d).station(d["stations"][0]["id"]).pose
    assert pose.quat == pytest.approx((0.5**0.5, 0.0, 0.0, 0.5**0.5))


# refusing bad input -----------------------------------------------------------------------------
def _load_edited(tmp_path: Path, edit: Any) -> str:
    d = world_to_dict(rotor_world())
    edit(d)
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(d), encoding="utf-8")
    with pytest.raises(StoreError) as e:
        load_world_json(path)
    assert str(path) in str(e.value)
    return str(e.value)


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (
            lambda d: d["objects"][0].update(mass=-1),
            "$.objects[0].mass: expected a number > 0, found -1",
        ),
        (
            lambda d: d["stations"][1]["pose"].update(xyz=[1, 2]),
            "$.stations[1].pose.xyz: expected an array of 3 numbers, found an array [1, 2]",
        ),
        (
            lambda d: d["robots"][0]["capabilities"].update(base_kind="tracked"),
            "$.robots[0].capabilities.base_kind: expected one of 'holonomic', 'differential', "
            'found a string "tracked"',
        ),
        (
            lambda d: d["robots"][0]["capabilities"].update(has_platform="yes"),
            "$.robots[0].capabilities.has_platform: expected true or false",
        ),
        (lambda d: d["floor"].append(3.0), "$.floor: expected an array of 2 positive numbers"),
        (lambda d: d["objects"][2].update(colour="red"), "$.objects[2]: unknown key 'colour'"),
        (lambda d: d["objects"][1].pop("size"), "$.objects[1]: missing key 'size'"),
        (lambda d: d["surfaces"][0].update(label=""), "$.surfaces[0].label: expected a non-empty"),
        (lambda d: d.update(objects={}), "$.objects: expected an array, found an object"),
        (
            lambda d: d["objects"][0]["location"].update(on="nowhere"),
            "$.objects[0]: unknown surface 'nowhere'",
        ),
        (
            lambda d: d["objects"][0].update(location={"under": "x"}),
            '$.objects[0].location: expected {"on": surface, "at": pose}, {"held_by"',
        ),
        (
            lambda d: d["objects"][1].update(id=d["objects"][0]["id"]),
            "$.objects[1]: duplicate id 'box1'",
        ),
        (
            lambda d: d["stations"][0]["pose"].update(quat_wxyz=[0, 0, 0, 0]),
            "$.stations[0].pose.quat_wxyz: expected a non-zero quaternion",
        ),
        (lambda d: d.update(version="1"), "$.version: expected an integer, found a string"),
        (lambda d: d.update(version=0), "$.version: expected version 1, found 0"),
    ],
)
def test_load_names_file_json_path_expected_and_found(
    tmp_path: Path, edit: Any, expected: str
) -> None:
    assert expected in _load_edited(tmp_path, edit)


def test_load_refuses_two_objects_in_one_gripper(tmp_path: Path) -> None:
    def edit(d: dict[str, Any]) -> None:
        grasp = {"xyz": [0, 0, 0.1], "quat_wxyz": [1, 0, 0, 0]}
        for o in d["objects"][:2]:
            o["location"] = {"held_by": "little_helper", "grasp": grasp}

    assert "already holds 'box1'" in _load_edited(tmp_path, edit)


@pytest.mark.parametrize(
    "document",
    [[1, 2, 3], {"type": "FeatureCollection"}, {"format": "skillplan-trace", "version": 1}, "x"],
)
def test_load_refuses_foreign_json(document: object) -> None:
    with pytest.raises(StoreError, match="not a skillplan world file"):
        loads_world(json.dumps(document), "foreign.json")


def test_load_refuses_newer_version_and_says_to_upgrade() -> None:
    d = world_to_dict(rotor_world())
    d["version"] = 2
    with pytest.raises(StoreError, match=r"version 2 is newer .* upgrade skillplan"):
        world_from_dict(d, "new.json")


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ('{"format": "skillplan-world",\n  "version": 1,,}', "line 2, column"),
        ('{"format": "skillplan-world", "version": NaN}', "NaN is not allowed"),
        ('{"format": "skillplan-world", "format": "x"}', "duplicate key 'format'"),
    ],
)
def test_load_refuses_invalid_json_saying_where(text: str, expected: str) -> None:
    with pytest.raises(StoreError, match=expected):
        loads_world(text, "bad.json")


def test_load_refuses_binary_and_missing_files(tmp_path: Path) -> None:
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(StoreError, match="not a text"):
        load_world_json(tmp_path / "bin.json")
    with pytest.raises(StoreError, match="cannot read world file"):
        load_world_json(tmp_path / "missing.json")


# atomic writes ----------------------------------------------------------------------------------
def test_save_of_unsaveable_world_leaves_old_file_and_no_temp_file(tmp_path: Path) -> None:
    path = tmp_path / "w.json"
    save_world_json(rotor_world(), path)
    before = sha256(path)
    bad = rotor_world()
    bad.move_robot("little_helper", Pose((float("nan"), 0.0, 0.0)), None)
    with pytest.raises(StoreError, match=r"\$\.robots\[0\]\.pose\.xyz\[0\] is nan"):
        save_world_json(bad, path)
    assert sha256(path) == before
    assert os.listdir(tmp_path) == ["w.json"]


def test_save_failing_at_replace_leaves_old_file_and_no_temp_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "w.json"
    save_world_json(rotor_world(), path)
    before = sha256(path)
    changed = rotor_world()
    changed.remove_object("box3")

    def fail(*args: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(StoreError, match="left unchanged"):
        save_world_json(changed, path)
    assert sha256(path) == before
    assert os.listdir(tmp_path) == ["w.json"]


def test_save_replaces_the_whole_file(tmp_path: Path) -> None:
    path = tmp_path / "w.json"
    path.write_text("x" * 100_000, encoding="utf-8")
    world = rotor_world()
    save_world_json(world, path)
    assert load_world_json(path) == world


def test_save_refuses_a_world_that_would_not_load_back(tmp_path: Path) -> None:
    world = rotor_world()
    broken = copy.deepcopy(world)
    station = broken.stations.pop("warehouse")  # a surface still names it
    assert station.id == "warehouse"
    with pytest.raises(StoreError, match=r"would not load back.*unknown station 'warehouse'"):
        save_world_json(broken, tmp_path / "w.json")
    assert not (tmp_path / "w.json").exists()
