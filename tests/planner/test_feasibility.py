"""Geometry before planning: reach and IK of every pick and place, as planner facts; what no
robot can do is reported before anything moves."""

from __future__ import annotations

import pytest

from domain.goal_parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor, RunStatus
from planner.execution.feasibility import Feasibility
from planner.execution.session import SKILL_PROFILES, open_session
from planner.execution.trace import Trace
from skills.context import SkillContext
from skills.faults import FaultPlan
from skills.library import get_skill


def _deep_box_world():  # type: ignore[no-untyped-def]
    """factory_small with the full rotor box at the back of the warehouse table."""
    session = open_session("factory_small")
    session.world.put_on_at("box1", "warehouse_table", 0.5, 0.72, 0.0)
    return session


def test_out_of_reach_pairs_become_planner_facts() -> None:
    session = _deep_box_world()
    world = session.world
    check = Feasibility(SKILL_PROFILES)
    check.apply(world, sorted(world.robots))
    assert {("little_helper", "box1"), ("pr2", "box1")} <= world.out_of_reach
    assert ("pr2", "box2") not in world.out_of_reach  # near the edge: reachable


@pytest.mark.sim
def test_an_unreachable_object_is_reported_before_any_motion() -> None:
    session = _deep_box_world()
    world = session.world
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    trace = Trace(None)
    start = {r: backend.primitives(r).base_pose() for r in world.robots}
    result = Executor(world, backend, SKILL_PROFILES, trace=trace).run(
        parse_goal("full rotor box on packing table", world)
    )
    assert result.status is RunStatus.UNREACHABLE
    assert not result.steps  # nothing moved
    said = [e["what"] for e in trace.events if e["event"] == "infeasible"]
    assert said == [
        "full rotor box: out of reach of little_helper (0.80 m high, 0.77 m deep) "
        "and pr2 (0.80 m high, 0.77 m deep)"
    ]
    assert said[0] in result.message
    for r, pose in start.items():
        assert backend.primitives(r).base_pose().distance(pose) < 1e-3


@pytest.mark.sim
def test_the_deepest_pick_the_check_accepts_succeeds_in_the_physics() -> None:
    """At the reach limit the check before planning and the pick agree: the deepest spot the IK
    probe accepts (same grasps and pregrasps, from behind the dock) is picked in the physics,
    from where the robot stands and on what its camera sees."""
    session = open_session("pr2_tabletop")
    world = session.world
    for other in ("blue_box", "green_box", "small_box"):
        world.remove_object(other)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    check = Feasibility(SKILL_PROFILES, backend.reach_ik)  # type: ignore[attr-defined]
    depths = [round(0.30 + 0.02 * k, 2) for k in range(20)]  # along the table's width [m]
    accepted = []
    for y in depths:
        world.put_on_at("red_box", "table_1", 0.6, y, 0.0)
        accepted.append(check.pick(world, "pr2", "red_box").ok)
    assert accepted[0] and not accepted[-1]  # the limit lies on the table
    deepest = depths[max(k for k, ok in enumerate(accepted) if ok)]
    world.put_on_at("red_box", "table_1", 0.6, deepest, 0.0)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    ctx = SkillContext(world, "pr2", SKILL_PROFILES["pr2"], backend)
    result = get_skill("pick").run(ctx, get_skill("pick").bind(ctx, object="red_box"))
    assert result.ok, result.describe()
