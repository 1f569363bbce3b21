"""Geometry before planning: reach and IK of every pick and place, as planner facts; what no
robot can do is reported before anything moves."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from domain.goals.parse import parse_goal
from domain.world.entities import Obstacle, OnSurface, Robot, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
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


def _halls(gap: float) -> World:
    """Two halves of a 10 x 5 m floor joined by a way ``gap`` [m] wide at the top; a table and
    station in each half; a Little Helper docked at the right one, a PR2 at the left one; a part
    on each table."""
    w = World("halls")
    w.floor = (10.0, 5.0)
    wall = (0.3, 5.0 - gap, 2.0)
    w.add_obstacle(Obstacle("wall", "wall", wall, Pose.from_xyz_yaw(5.0, wall[1] / 2, 0.0, 0.0)))
    for k, (x, yaw, rid, model) in enumerate(
        ((1.6, math.pi, "pr2", "pr2"), (8.4, 0.0, "lh", "little_helper")), start=1
    ):
        station = Pose.from_xyz_yaw(x, 2.0, 0.0, yaw)
        w.add_station(Station(f"s{k}", f"s{k}", station))
        corner = station @ Pose.from_xyz_yaw(0.05, 0.6, 0.75, -math.pi / 2)
        w.add_surface(Surface(f"t{k}", f"t{k}", "table", (1.2, 0.6), 0.75, corner, station=f"s{k}"))
        m = SKILL_PROFILES[model].model
        w.add_robot(Robot(rid, rid, model, m.capabilities, m.base_at(station), f"s{k}"))
        local = Pose.from_xyz_yaw(0.6, 0.2, 0.05, 0.0)
        w.add_object(
            WorldObject(f"p{k}", f"p{k}", "part", (0.06, 0.06, 0.1), 0.3, OnSurface(f"t{k}", local))
        )
    return w


@pytest.mark.parametrize(("gap", "lh_crosses"), [(1.3, False), (2.0, True)])
def test_a_station_a_robot_cannot_drive_to_is_out_of_its_reach(
    gap: float, lh_crosses: bool
) -> None:
    world = _halls(gap)  # the PR2 (0.62 m drive radius) passes 1.3 m, the Little Helper does not
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    check = Feasibility(SKILL_PROFILES, backend.reach_ik)  # type: ignore[attr-defined]
    no_way = "no way to drive to s1"
    assert (check.pick(world, "lh", "p1").why == no_way) is not lh_crosses
    assert (check.place(world, "lh", "t1").why == no_way) is not lh_crosses
    assert check.pick(world, "pr2", "p2").why != "no way to drive to s2"  # the PR2 passes


def test_what_a_robot_holds_now_does_not_count_against_its_next_pick() -> None:
    verdicts = []
    for holding in (False, True):
        world = open_session("pr2_tabletop").world
        if holding:
            grasp = Pose.from_rotation(np.diag([1.0, -1.0, -1.0]), (0.0, 0.0, 0.02))
            world.grasp("small_box", "pr2", grasp)  # held from the start, in the physics too
        backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
        assert backend.primitives("pr2").attached is not None or not holding  # type: ignore[attr-defined]
        check = Feasibility(SKILL_PROFILES, backend.reach_ik)  # type: ignore[attr-defined]
        verdicts.append(
            [check.pick(world, "pr2", o).ok for o in ("red_box", "blue_box", "green_box")]
        )
    assert verdicts[0] == verdicts[1] and any(verdicts[0])


def test_a_redetection_within_noise_keeps_its_verdict_a_moved_or_turned_object_is_checked_again() -> (
    None
):
    world = open_session("factory_small").world
    probes: list[str] = []

    def ik(robot, base, targets, touching):  # type: ignore[no-untyped-def]
        probes.append(robot)
        return True

    check = Feasibility(SKILL_PROFILES, ik)
    loc = world.object("box1").location
    assert isinstance(loc, OnSurface)
    x, y, yaw = loc.local.position[0], loc.local.position[1], loc.local.yaw
    assert check.pick(world, "pr2", "box1").ok
    calls = check.calls
    world.put_on_at("box1", loc.surface, x + 0.003, y - 0.002, yaw)  # detection noise
    check.pick(world, "pr2", "box1")
    assert check.calls == calls
    world.put_on_at("box1", loc.surface, x + 0.03, y, yaw)  # pushed 3 cm
    check.pick(world, "pr2", "box1")
    assert check.calls == calls + 1
    world.put_on_at("box1", loc.surface, x + 0.03, y, yaw + math.pi / 4)  # turned
    check.pick(world, "pr2", "box1")
    assert check.calls == calls + 2


def test_an_object_the_robot_cannot_turn_a_camera_to_is_out_of_its_reach() -> None:
    """The Little Helper's mast camera is fixed: the near left corner of the table lies within its
    arm's reach but out of its view from the dock, where the pick must redetect it. Said before
    anything moves; the PR2 turns its head to what lies beyond its straight view."""
    world = open_session("pr2_tabletop", "little_helper").world
    world.put_on_at("small_box", "table_1", 0.08, 0.08, 0.0)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    blind = Feasibility(SKILL_PROFILES, backend.reach_ik)  # type: ignore[attr-defined]
    assert blind.pick(world, "little_helper", "small_box").ok  # reach and IK alone accept it
    trace = Trace(None)
    result = Executor(world, backend, SKILL_PROFILES, trace=trace).run(
        parse_goal("holding small box", world, "little_helper")
    )  # before, the pick was tried in the physics and failed its redetection until the budget ended
    assert result.status is RunStatus.UNREACHABLE and not result.steps
    said = [e["what"] for e in trace.events if e["event"] == "infeasible"]
    assert said == ["small box: out of reach of little_helper (out of its camera's view)"]
    pr2 = open_session("pr2_tabletop").world  # green box: beyond the head's straight view
    sim = make_backend("sim", pr2.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    check = Feasibility(SKILL_PROFILES, sim.reach_ik, sim.sight)  # type: ignore[attr-defined]
    assert not sim.primitives("pr2").in_view(pr2.object_pose("green_box"))  # type: ignore[attr-defined]
    assert check.pick(pr2, "pr2", "green_box").ok


def _symbolic_run(session, goal: str):  # type: ignore[no-untyped-def]
    world = session.world
    backend = make_backend("symbolic", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    return Executor(world, backend, SKILL_PROFILES, trace=Trace(None)).run(parse_goal(goal, world))


def test_an_object_over_every_payload_is_refused_before_motion() -> None:
    session = open_session("factory_small")
    session.world.objects["box1"] = replace(session.world.object("box1"), mass=25.0)
    result = _symbolic_run(session, "full rotor box on packing table")
    assert result.status is RunStatus.UNREACHABLE
    assert not result.steps
    assert "little_helper (25.0 kg, over the 5.8 kg arm payload)" in result.message
    assert "pr2 (25.0 kg, over the 1.8 kg arm payload)" in result.message


def test_an_object_wider_than_every_gripper_is_refused_before_motion() -> None:
    session = open_session("factory_small")
    box = session.world.object("box1")
    session.world.objects["box1"] = replace(box, size=(0.3, 0.3, 0.2))
    result = _symbolic_run(session, "full rotor box on packing table")
    assert result.status is RunStatus.UNREACHABLE
    assert "pr2 (30 x 30 x 20 cm, wider than its gripper opens (9 cm))" in result.message


def test_an_object_only_one_robot_lifts_goes_to_that_robot() -> None:
    session = open_session("factory_small")
    world = session.world
    world.objects["box1"] = replace(world.object("box1"), mass=3.0)  # over the PR2's 1.8 kg
    Feasibility(SKILL_PROFILES).apply(world, sorted(world.robots))
    assert ("pr2", "box1") in world.out_of_reach
    assert ("little_helper", "box1") not in world.out_of_reach
