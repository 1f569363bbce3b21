"""PDDL export: planners nobody here wrote parse and solve the files, names map back, and the
robots' capabilities shape the domain."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import up_fast_downward
from hypothesis import given
from hypothesis import strategies as st

from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem, read_plan_text, write_pddl
from domain.pddl.names import NameMap, sanitize
from planner.execution.session import open_session
from skills.library import planning_schemas

FD = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
PAPER = [
    "drive_to_station",
    "pick",
    "place_on_platform",
    "drive_to_station",
    "pick_from_platform",
    "place",
]


def _export(
    tmp_path: Path,
    scenario: str = "rotor_press",
    goal: str = "box1 on press table",
    robot: str | None = None,
):
    session = open_session(scenario, robot)
    export = build_problem(
        session.world, parse_goal(goal, session.world), planning_schemas(), session.robots
    )
    write_pddl(export, tmp_path)
    return export


def _fast_downward(folder: Path) -> None:
    """The FD driver (lama-first) on folder/domain.pddl and problem.pddl: writes sas_plan."""
    subprocess.run(
        [sys.executable, str(FD), "--alias", "lama-first", "domain.pddl", "problem.pddl"],
        cwd=folder,
        check=True,
        capture_output=True,
        timeout=120,
    )


def test_fast_downward_driver_solves_the_exported_files(tmp_path: Path) -> None:
    export = _export(tmp_path)
    _fast_downward(tmp_path)
    actions, _ = read_plan_text(export, (tmp_path / "sas_plan").read_text())
    assert [a.schema.name for a in actions][-5:] == PAPER[1:]
    assert actions[-1].binding == {
        "robot": "little_helper",
        "object": "box1",
        "surface": "rotor_press_table",
        "station": "rotor_press_station",
    }


def test_pyperplan_command_solves_the_exported_files(tmp_path: Path) -> None:
    export = _export(tmp_path)
    pyperplan = Path(sys.executable).parent / "pyperplan"
    subprocess.run(
        [str(pyperplan), "-H", "hff", "-s", "gbf", "domain.pddl", "problem.pddl"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        timeout=120,
    )
    actions, _ = read_plan_text(export, (tmp_path / "problem.pddl.soln").read_text())
    assert [a.schema.name for a in actions] == PAPER


def test_existential_goals_stay_strips_and_report_the_choice(tmp_path: Path) -> None:
    export = _export(tmp_path, goal="box on press table")
    domain = (tmp_path / "domain.pddl").read_text()
    assert "achieve_goal_0_0" in domain and "(or" not in domain and "exists" not in domain
    pyperplan = Path(sys.executable).parent / "pyperplan"
    subprocess.run(
        [str(pyperplan), "domain.pddl", "problem.pddl"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        timeout=120,
    )
    _, chosen = read_plan_text(export, (tmp_path / "problem.pddl.soln").read_text())
    assert len(chosen) == 1 and chosen[0].args[1] == "rotor_press_table"


def test_capabilities_shape_the_domain(tmp_path: Path) -> None:
    lh = {a.name for a in _export(tmp_path / "lh").problem.actions}
    pr2 = {a.name for a in _export(tmp_path / "pr2", robot="pr2").problem.actions}
    # both start off every station, so "park" (make way for another robot) is exported too
    assert lh == {
        "drive_to_station",
        "pick",
        "pick_from_platform",
        "place",
        "place_on_platform",
        "park",
    }
    assert pr2 == {"drive_to_station_holding", "pick", "place", "park"}
    both = {
        a.name
        for a in _export(
            tmp_path / "both", "factory_small", "box1 on packing table"
        ).problem.actions
    }
    assert both == lh | pr2


def test_dotted_and_spaced_names_are_sanitized_and_map_back() -> None:
    names = NameMap()
    assert names.add("box.1") == "box_1"
    assert names.add("box_1") == "box_1_2"  # a clash gets a suffix, both stay reversible
    assert names.add("Rotor Press Table") == "rotor_press_table"
    assert names.ident("BOX_1") == "box.1"
    assert sanitize("1st box") == "n_1st_box" and sanitize("and") == "and_"


@given(st.lists(st.text(min_size=1, max_size=12), min_size=1, max_size=20, unique=True))
def test_name_map_is_a_bijection(idents: list[str]) -> None:
    names = NameMap()
    pddl = [names.add(i) for i in idents]
    assert len(set(pddl)) == len(pddl)
    assert all(names.ident(p) == i for p, i in zip(pddl, idents, strict=True))
    assert all(p[0].isalpha() and p == p.lower() for p in pddl)


def test_objects_named_like_predicates_or_actions_keep_their_own_pddl_names(
    tmp_path: Path,
) -> None:
    session = open_session("rotor_press")
    world = session.world
    for old, new in (("box1", "pick"), ("box2", "on")):
        world.objects[new] = replace(world.objects.pop(old), id=new)
    export = build_problem(
        world, parse_goal("full rotor box on press table", world), planning_schemas()
    )
    assert export.names.pddl("pick") == "pick_" and export.names.pddl("on") == "on_"
    write_pddl(export, tmp_path)
    _fast_downward(tmp_path)
    actions, _ = read_plan_text(export, (tmp_path / "sas_plan").read_text())
    assert actions[-1].schema.name == "place" and actions[-1].binding["object"] == "pick"
