"""Scenario files: bundled ones load; malformed ones are refused with file, key, expected, found."""

from __future__ import annotations

import json
import tomllib
from importlib import resources
from pathlib import Path

import pytest
from jsonschema import Draft7Validator

from planner.cli.app import main
from planner.execution.session import MODELS
from scenarios.errors import ScenarioError
from scenarios.loader import bundled, load_scenario, load_world

ROTOR = Path(__file__).parents[2] / "scenarios" / "bundled" / "rotor_press.toml"


def test_bundled_scenarios_load_with_descriptions() -> None:
    names = bundled()
    assert {"rotor_press", "pr2_tabletop", "factory_small"} <= set(names)
    for name, description in names.items():
        assert description, name
        assert load_world(name, MODELS).objects


def test_rotor_press_is_the_papers_task() -> None:
    w = load_world("rotor_press", MODELS)
    assert w.get_object_id("full rotor box", near="warehouse") == "box1"
    assert w.surface("rotor_press_table").size[0] >= 1.5
    assert w.surface("rotor_press_table").contains(1.40, 0.25)
    assert w.platform_of("little_helper").contains(0.30, 0.55)
    assert w.robot("little_helper").station is None  # starts away from both stations


def _broken(tmp_path: Path, old: str, new: str) -> Path:
    text = ROTOR.read_text()
    assert old in text
    path = tmp_path / "broken.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "size = [1.2, 0.8]",
            "size = [1.2]",
            "surfaces[0].size: expected a list of 2 positive numbers, found [1.2]",
        ),
        (
            'model = "little_helper"',
            'model = "r2d2"',
            "robots[0].model: expected one of little_helper, pr2, found 'r2d2'",
        ),
        ('on = "warehouse_table"', 'on = "kitchen"', "unknown surface 'kitchen'"),
        (
            "at = [0.60, 0.20, 0.0]",
            "at = [3.0, 0.25, 0.0]",
            "objects[0].at: expected a point on 'warehouse_table'",
        ),
        (
            'label = "warehouse"\n',
            'label = "warehouse"\ncolour = "red"\n',
            "stations[0]: unknown key 'colour'",
        ),
        ('id = "box2"', 'id = "box1"', "duplicate id 'box1'"),
        ("[scenario]", "[scenario\n", "not valid TOML"),
    ],
)
def test_malformed_files_name_the_problem(tmp_path: Path, old: str, new: str, message: str) -> None:
    path = _broken(tmp_path, old, new)
    with pytest.raises(ScenarioError) as e:
        load_scenario(path, MODELS)
    assert message in str(e.value)
    assert str(path) in str(e.value)


def test_unknown_bundled_name_lists_the_bundled_ones() -> None:
    with pytest.raises(ScenarioError, match="rotor_press"):
        load_scenario("rotorpress", MODELS)


def test_the_published_json_schema_accepts_the_bundled_files_and_refuses_a_broken_one(
    tmp_path: Path,
) -> None:
    """`skillplan schema scenario` is what an editor checks a file against as it is typed."""
    assert main(["schema", "scenario", "--out", str(tmp_path / "s" / "scenario.json")]) == 0
    checker = Draft7Validator(json.loads((tmp_path / "s" / "scenario.json").read_text()))
    for name in bundled():
        text = resources.files("scenarios").joinpath("bundled", f"{name}.toml").read_text()
        assert not list(checker.iter_errors(tomllib.loads(text))), name
    broken = tomllib.loads(ROTOR.read_text().replace("size = [1.2, 0.8]", "size = [1.2]", 1))
    assert [list(e.absolute_path) for e in checker.iter_errors(broken)] == [["surfaces", 0, "size"]]
