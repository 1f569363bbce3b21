"""Truth and belief apart: each committed step checkpoints the physics in the run folder, and a
resume restores the physics from it (not from the belief): an object a fault took out of the
factory stays out, and the object frictions are those drawn at the start."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from domain.store.world_store import WorldStore
from domain.world.pose import Pose
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.resume import RunFolder, physics_path, restore_physics
from planner.execution.session import SKILL_PROFILES, open_session
from robots.sim.disturbances import OUTSIDE, set_object_pose
from skills.faults import FaultPlan
from skills.library import get_skill


@pytest.mark.sim
def test_resume_restores_a_removed_object_as_removed(tmp_path: Path) -> None:
    world = open_session("rotor_press").world
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 5))
    store = WorldStore.create(tmp_path / "world.sqlite", world, {"scenario": "rotor_press"})
    set_object_pose(backend.scene, "box2", Pose((*OUTSIDE, 0.06)))  # taken out of the factory
    ex = Executor(world, backend, SKILL_PROFILES, store=store, seed=5)
    ex.run_call(get_skill("scan").bind(ex.context("little_helper")), attempt=0)
    frictions = backend.scene.model.geom_friction.copy()
    store.close()
    assert physics_path(tmp_path, 1).is_file()

    with WorldStore.open(tmp_path / "world.sqlite") as again:
        belief = again.world()
    assert "box2" in belief.objects  # the robot did not see it go: the belief still has it
    # the resume builds the scene from the belief, with another seed (as `run --resume` does)
    opts = BackendOptions(FaultPlan(), 6)
    fresh = make_backend("sim", belief.copy(), SKILL_PROFILES, opts)
    assert np.hypot(*fresh.scene.object_pose("box2").position[:2]) < 10  # resurrected
    assert not np.allclose(fresh.scene.model.geom_friction, frictions)  # drawn anew
    assert restore_physics(fresh, RunFolder(tmp_path, {}), 1)
    assert np.hypot(*fresh.scene.object_pose("box2").position[:2]) > 20  # still out
    assert np.allclose(fresh.scene.model.geom_friction, frictions)
