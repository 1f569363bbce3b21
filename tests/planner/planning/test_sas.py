"""auto's own route: grounding straight from the world model and the SAS+ encoding."""

from __future__ import annotations

from domain.pddl.export import build_problem
from domain.predicates import Atom
from planner.execution.session import open_session
from planner.planning import sas
from planner.planning.grounding import GroundOp, GroundTask, ground
from skills.library import planning_schemas


def _task(text: str) -> GroundTask:
    s = open_session("rotor_press")
    return ground(s.world, s.goal(text), planning_schemas())


def test_grounding_joins_static_facts_first() -> None:
    task = _task("box1 on press table")
    picks = [op.action for op in task.ops if op.action and op.action.schema.name == "pick"]
    assert picks and all(
        (a.binding["surface"], a.binding["station"])
        in {("warehouse_table", "warehouse"), ("rotor_press_table", "rotor_press_station")}
        for a in picks
    )


def test_the_same_goal_grounds_the_actions_the_pddl_export_declares() -> None:
    s = open_session("rotor_press")
    goal = s.goal("box on press table and box on platform")
    task = ground(s.world, goal, planning_schemas())
    export = build_problem(s.world, goal, planning_schemas())
    assert {op.action.schema.name for op in task.ops if op.action} <= set(export.schemas)
    assert {op.name for op in task.ops if op.action is None} == {
        "finish",
        *export.goal_actions,
    }


def test_object_places_and_robot_stations_are_multi_valued_variables() -> None:
    enc = sas.encode(_task("box1 on press table"))
    var, _ = enc.values[Atom("on", ("box1", "warehouse_table"))]
    assert enc.values[Atom("holding", ("little_helper", "box1"))][0] == var
    assert not enc.binary[var]
    assert enc.binary[enc.values[Atom("gripper_empty", ("little_helper",))][0]]


def test_a_group_an_operator_could_break_falls_back_to_binary_variables() -> None:
    a, b = Atom("on", ("o", "s1")), Atom("on", ("o", "s2"))
    teleport = GroundOp("t", frozenset(), frozenset(), frozenset({b}), frozenset())
    task = GroundTask(frozenset({a}), frozenset({a, b}), frozenset(), (teleport,))
    enc = sas.encode(task)
    assert enc.binary[enc.values[a][0]] and enc.binary[enc.values[b][0]]
    found = sas.search(task, 30.0)  # both true at once: only possible without the group
    assert found.status == "solved" and [op.name for op in found.plan] == ["t"]
