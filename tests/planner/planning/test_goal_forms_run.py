"""Every goal form through the session's `plan` and a symbolic `run` (the code path of the CLI,
the API and the console): the run reaches the goal, and the plan's chosen options say where a
cleared object went."""

from __future__ import annotations

from pathlib import Path

import pytest

from planner import open_session

FORMS = (
    "clear the warehouse table",
    "nothing on the platform",
    "box1 and box2 on the press table",
    "the little helper brings box1 to the press table",
    "box1 on the press table or the platform",
    "two boxes on the press table",
    "a box on the press table and the other box on the platform",
    "clear the warehouse table onto the press table",
)


@pytest.mark.parametrize("text", FORMS)
def test_every_form_plans_and_runs_symbolically(text: str, tmp_path: Path) -> None:
    s = open_session("rotor_press")
    planned = s.plan(text)
    assert planned.solved, planned.message
    result = s.run(text, backend="symbolic", run_dir=tmp_path / "run")
    assert result.to_json()["status"] == "succeeded", result.to_json()
    assert s.goal(text).holds(s.world)


def test_clearing_says_where_each_object_went() -> None:
    s = open_session("factory_trio")
    result = s.plan("clear the warehouse table")
    went = {a.args[0]: a.args[1] for a in result.chosen}
    assert set(went) == {"box1", "box2"}  # the two boxes on it, each to a table with room
    assert set(went.values()) <= {"assembly_table", "packing_table", "press_table"}
    assert [str(a) for a in result.chosen] == result.to_json()["chosen"]
