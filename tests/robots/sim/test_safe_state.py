"""Safe state after a failure, in the physics: a place that cannot reach its spot retreats
holding the object (arm in the transport posture), and after the next scan the belief has the
object in the gripper, where the physics has it: never in two places."""

from __future__ import annotations

import numpy as np
import pytest

from domain.world.entities import InGripper
from planner.bench.sim.layouts import audit
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.faults import FaultPlan
from skills.library import get_skill
from skills.results import SkillCall

pytestmark = pytest.mark.sim


def test_a_failed_place_retreats_holding_and_the_object_is_in_one_place() -> None:
    world = open_session("pr2_tabletop").world
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    ex = Executor(world, backend, SKILL_PROFILES)
    pick = get_skill("pick").bind(ex.context("pr2"), object="red_box")
    assert ex.run_call(pick, attempt=0).ok
    # a place at the back corner of the table, beyond the arm (as a stale belief would send it)
    args = {"robot": "pr2", "object": "red_box", "surface": "table_1",
            "station": "table_1_station", "x": 0.06, "y": 0.64}  # fmt: skip
    call = SkillCall.make("place", "place", args)
    outcome = backend.execute(get_skill("place"), ex.context("pr2"), call)
    assert outcome.failed_step == "planned motion to pre-place pose"
    prims = backend.primitives("pr2")
    assert prims.gripper_state().holding  # retreated holding it
    transport = np.array(prims.handle.profile.arm_posture("transport"))
    assert np.max(np.abs(backend.scene.arm_joints("pr2") - transport)) < 0.05
    assert ex.run_call(get_skill("scan").bind(ex.context("pr2")), attempt=-1).ok
    loc = world.object("red_box").location
    assert isinstance(loc, InGripper) and loc.robot == "pr2"
    assert audit(world, backend) == (0, 0)  # nothing lost, nothing in two places (the truth)
