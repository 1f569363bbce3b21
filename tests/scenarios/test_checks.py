"""Load-time layout checks: a station off the floor, a surface beyond every robot's reach, a robot
starting inside an obstacle and two overlapping objects are refused with the file, the key and
what to change; an object no robot lifts loads with a warning that says so."""

from __future__ import annotations

from pathlib import Path

import pytest

from planner.cli.app import main
from planner.execution.session import MODELS
from scenarios.checks import check_world
from scenarios.errors import ScenarioError
from scenarios.loader import bundled, load_scenario

ROTOR = Path(__file__).parents[2] / "scenarios" / "bundled" / "rotor_press.toml"

BAD_LAYOUTS = [
    (  # the rotor press station 4 m beyond the 8 m floor (told alone: not as a reach problem)
        "pose = [5.45, 4.0, 90.0]",
        "pose = [12.0, 4.0, 90.0]",
        "stations[1].pose ('rotor_press_station'): (12.00, 4.00) is off the 8 x 6 m floor",
        "move it onto the floor or make 'scenario.floor' larger",
    ),
    (  # the press table's near edge 0.6 m in front of its station
        "origin = [4.2, 4.05, 0.0]",
        "origin = [4.2, 4.6, 0.0]",
        "surfaces[1] ('rotor_press_table'): no point of it is within the arm's reach",
        "move the surface's origin toward the station",
    ),
    (  # the Little Helper starts where the rotor press stands
        "start = [0.8, 3.0, 0.0]",
        "start = [3.8, 4.4, 0.0]",
        "robots[0].start ('little_helper'): its base at (3.80, 4.40) overlaps obstacle 'rotor_press'",
        "move 'start' to a free spot",
    ),
    (  # the empty rotor box put half onto the full one
        "at = [0.85, 0.20, 0.0]",
        "at = [0.66, 0.20, 0.0]",
        "objects[1].at ('box2'): overlaps 'box1' on 'warehouse_table'",
        "so that the two footprints do not touch",
    ),
]


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = ROTOR.read_text()
    assert old in text
    path = tmp_path / "layout.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(("old", "new", "problem", "way_out"), BAD_LAYOUTS)
def test_bad_layouts_are_refused_at_load(
    tmp_path: Path, old: str, new: str, problem: str, way_out: str
) -> None:
    path = _variant(tmp_path, old, new)
    with pytest.raises(ScenarioError) as e:
        load_scenario(path, MODELS)
    assert f"{path}: {problem}" in str(e.value)
    assert way_out in str(e.value)


@pytest.mark.parametrize("name", sorted(bundled()))
def test_every_bundled_layout_loads_and_passes_the_checks(name: str) -> None:
    world = load_scenario(name, MODELS).world
    assert world.robots and world.stations and world.objects, f"{name} is empty"
    check_world(world, name, MODELS)  # raises ScenarioError naming every problem
    assert all(world.robot(r).model in MODELS for r in world.robots)


def test_a_bad_layout_exits_2_and_leaves_the_file(capsys, tmp_path):  # type: ignore[no-untyped-def]
    old, new, problem, _ = BAD_LAYOUTS[0]
    path = _variant(tmp_path, old, new)
    before = path.read_bytes()
    assert main(["plan", str(path), "--goal", "box1 on press table"]) == 2
    assert problem in capsys.readouterr().err
    assert path.read_bytes() == before


def test_a_station_off_the_floor_is_not_told_as_a_reach_problem(tmp_path: Path) -> None:
    path = _variant(tmp_path, "pose = [5.45, 4.0, 90.0]", "pose = [12.0, 4.0, 90.0]")
    with pytest.raises(ScenarioError) as e:
        load_scenario(path, MODELS)
    assert "reach" not in str(e.value)


def test_an_object_no_robot_lifts_loads_with_a_warning(tmp_path: Path) -> None:
    path = _variant(tmp_path, "mass = 1.0", "mass = 25.0")
    scenario = load_scenario(path, MODELS)
    assert scenario.warnings == (
        f"{path}: objects[0] ('box1'): 25 kg is more than any robot of the scenario lifts "
        "(little_helper 5.8 kg); no goal can move it: lower its 'mass' or add a robot that "
        "lifts it",
    )
    assert load_scenario(_variant(tmp_path, "mass = 1.0", "mass = 5.0"), MODELS).warnings == ()
