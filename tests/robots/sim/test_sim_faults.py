"""Recovery in the physics: a slipping grasp, an occupied place spot and a displaced object are
seen by the robot's own sensing and replanned around, in MuJoCo."""

from __future__ import annotations

import pytest

from domain.errors import BadInputError
from domain.goals.parse import parse_goal
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import open_session
from planner.execution.trace import Trace
from skills.faults import parse_faults


@pytest.mark.sim
@pytest.mark.parametrize(
    ("fault", "failed"),
    [
        ("grasp_slip@pick", "object in gripper"),
        ("place_occupied@6", "place location empty"),
        ("object_displaced@pick", None),  # redetection inside the pick finds the new pose
    ],
)
def test_recovers_in_the_physics(fault: str, failed: str | None) -> None:
    session = open_session("rotor_press")
    opts = BackendOptions(parse_faults(fault), seed=5)
    backend = make_backend("sim", session.world.copy(), session.profiles, opts)
    trace = Trace(None)
    ex = Executor(session.world, backend, session.profiles, trace=trace, seed=5)
    result = ex.run(parse_goal("box1 on press table", session.world))
    assert result.ok, result.message
    assert any(e["event"] == "fault" for e in trace.events)
    if failed is not None:
        assert result.replans == 1
        names = [c.name for s in result.steps for c in s.result.failed_conditions]
        assert failed in names
        assert any(e["event"] == "replan" for e in trace.events)
    # the physics agrees: box1 rests on the rotor press table
    scene = backend.scene
    local = session.world.surface_pose("rotor_press_table").inverse() @ scene.object_pose("box1")
    assert session.world.surface("rotor_press_table").contains(*local.position[:2])
    assert abs(local.position[2] - 0.05) < 0.01


def test_faults_the_physics_cannot_inject_are_refused() -> None:
    session = open_session("rotor_press")
    with pytest.raises(BadInputError, match="not available with --backend sim"):
        make_backend(
            "sim",
            session.world.copy(),
            session.profiles,
            BackendOptions(parse_faults("drive_blocked@1")),
        )
