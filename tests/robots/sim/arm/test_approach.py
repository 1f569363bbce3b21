"""A pick's way in and a place's way down start from an arm configuration whose links stay
clear of everything along the straight motion (robots.sim.arm.approach): the wrist's force
sensor feels what the gripper meets, not an elbow on the table."""

from __future__ import annotations

import pytest

from planner.execution.backends import BackendOptions, make_backend
from planner.execution.session import open_session
from skills.context import SkillContext
from skills.faults import FaultPlan
from skills.primitives import CartesianResult, StopReason
from skills.results import SkillResult
from skills.task_api import drive_to_station, pick_up, place, task_session


@pytest.mark.sim
def test_the_pr2_picks_a_box_between_others_without_its_arm_pushing_a_neighbour():
    # factory_small's warehouse table: the full rotor box (box1) stands 0.15 m from box2 and
    # box4. A pregrasp solution with the elbow low runs the forearm into box2 on the way down.
    session = open_session("factory_small", "pr2")
    world = session.world
    backend = make_backend("sim", world.copy(), session.profiles, BackendOptions(FaultPlan(), 0))
    prims = backend.primitives("pr2")
    ctx = SkillContext(world, "pr2", session.profiles["pr2"], backend)
    stops: list[StopReason] = []
    move = prims.cartesian_move

    def recorded(*args, **kwargs) -> CartesianResult:
        out = move(*args, **kwargs)
        stops.append(out.stop)
        return out

    prims.cartesian_move = recorded  # type: ignore[method-assign]
    results: list[SkillResult] = []
    with task_session(ctx, results.append):
        drive_to_station("warehouse")
        neighbours = {o: backend.scene.object_pose(o) for o in ("box2", "box4")}
        stops.clear()
        pick_up("box1")
        way_in = stops[0]
        drive_to_station("assembly")
        stops.clear()
        place("assembly table")
        way_down = stops[0]
    assert all(r.ok for r in results), [r.describe() for r in results if not r.ok]
    assert way_in is StopReason.DISTANCE  # not a timeout with the arm held up by a box
    assert way_down is StopReason.CONTACT  # the held box on the table, felt at the wrist
    for o, before in neighbours.items():
        assert backend.scene.object_pose(o).distance(before) < 0.003, o
