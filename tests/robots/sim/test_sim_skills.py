"""Every skill in MuJoCo: its declared postconditions hold afterwards in the world model and in
the simulation state; and a reduced series of the seeded physics trials (the full series is
`skillplan bench trials`)."""

from __future__ import annotations

import math

import pytest

from domain.goals.parse import parse_goal
from domain.world.entities import InGripper, Missing, OnSurface
from domain.world.pose import Pose
from planner.bench.sim.trials import TOLERANCE, run_trial
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.session import SKILL_PROFILES, open_session
from skills.context import SkillContext
from skills.faults import FaultPlan
from skills.library import get_skill
from skills.primitives import ArmPosture, Detection, MotionResult
from skills.results import SkillResult
from skills.task_api import drive_to_station, pick_up, place, task_session


def _check_in_simulation(backend, world, result: SkillResult) -> None:
    """The declared effects, read off the physics rather than the world model."""
    scene, b = backend.scene, result.call.binding
    robot = b["robot"]
    for atom in get_skill(result.call.skill).schema(result.call.schema).postconditions(b):
        if atom.predicate == "robot_at" and atom.positive:
            dock = backend.profiles[world.robot(robot).model].model.base_at(
                world.station(atom.args[1]).pose
            )
            base = scene.base_pose(robot)
            assert dock.distance(base) < 0.02 and dock.angle_to(base) < math.radians(2)
        elif atom.predicate == "holding" and atom.positive:
            assert backend.primitives(robot).gripper_state().holding
            table_top = world.surface_pose(b["surface"]).position[2]
            assert scene.object_pose(atom.args[1]).position[2] > table_top + 0.08  # lifted
        elif atom.predicate == "on" and atom.positive:
            local = world.surface_pose(atom.args[1]).inverse() @ scene.object_pose(atom.args[0])
            size = world.object(atom.args[0]).size
            assert abs(local.position[2] - size[2] / 2) < 0.01  # resting on the top
            assert math.hypot(local.position[0] - b["x"], local.position[1] - b["y"]) < 0.02
        elif atom.predicate == "gripper_empty" and atom.positive:
            assert not backend.primitives(robot).gripper_state().holding


@pytest.mark.sim
@pytest.mark.parametrize(("scenario", "robot"), [("rotor_press", None), ("rotor_press", "pr2")])
def test_declared_postconditions_hold_in_the_model_and_the_physics(scenario, robot):
    session = open_session(scenario, robot)
    world = session.world
    backend = make_backend("sim", world.copy(), session.profiles, BackendOptions(FaultPlan(), 0))
    rid = next(iter(world.robots))
    ctx = SkillContext(world, rid, session.profiles[world.robot(rid).model], backend)
    results: list[SkillResult] = []
    with task_session(ctx, results.append):
        drive_to_station("warehouse")
        pick_up("box1")
        if world.platform_of(rid) is not None:
            place("platform", 0.30, 0.55)
            drive_to_station("rotor press station")
            pick_up("box1")
            place("rotor press table", 1.40, 0.25)  # the paper's spot
        else:
            drive_to_station("rotor press station")
            place("rotor press table")  # the placement sampler's spot
    assert [r.ok for r in results] == [True] * len(results)
    for r in results:
        assert all(c.ok for c in r.postconditions), r.describe()
    # the world model agrees with the physics after each kind of effect; checked at the end:
    loc = world.object("box1").location
    assert isinstance(loc, OnSurface) and loc.surface == "rotor_press_table"
    _check_in_simulation(backend, world, results[-1])
    assert not isinstance(world.object("box1").location, InGripper)


@pytest.mark.sim
def test_each_skill_effect_is_real_in_the_physics():
    session = open_session("pr2_tabletop")
    world = session.world
    backend = make_backend("sim", world.copy(), session.profiles, BackendOptions(FaultPlan(), 0))
    ctx = SkillContext(world, "pr2", session.profiles["pr2"], backend)

    def check(result: SkillResult) -> None:
        assert result.ok, result.describe()
        _check_in_simulation(backend, world, result)

    with task_session(ctx, check):
        pick_up("red_box")
        drive_to_station("table 2 station")
        place("table 2", 0.40, 0.30)


@pytest.mark.sim
@pytest.mark.parametrize(("task", "seed"), [("lh-rotor-cap", 101), ("pr2-tabletop", 102)])
def test_seeded_trial_with_randomised_poses_and_masses(task: str, seed: int) -> None:
    trial = run_trial(task, seed)
    assert trial.ok, trial.failure
    assert trial.error_m <= TOLERANCE


@pytest.mark.sim
def test_a_scan_from_a_step_back_finds_what_lies_under_the_camera_and_returns():
    session = open_session("pr2_tabletop")
    world = session.world
    world.put_on_at("red_box", "table_1", 0.6, 0.05, 0.0)  # at the near edge, below the view
    backend = make_backend("sim", world.copy(), session.profiles, BackendOptions(FaultPlan(), 0))
    prims = backend.primitives("pr2")
    dock = prims.base_pose()
    assert "red_box" not in {d.object_id for d in prims.detect(None)}
    world.mark_missing("red_box")
    ctx = SkillContext(world, "pr2", session.profiles["pr2"], backend)
    result = get_skill("scan").run(ctx, get_skill("scan").bind(ctx, back=0.5))
    assert result.ok, result.describe()
    loc = world.object("red_box").location
    assert isinstance(loc, OnSurface) and loc.surface == "table_1"
    assert math.hypot(*world.local_xy("red_box")) == pytest.approx(math.hypot(0.6, 0.05), abs=0.02)
    assert prims.base_pose().distance(dock) < 0.02  # back where it stood


def _edge_of_view():  # type: ignore[no-untyped-def]
    """edge_of_view (parts under and beside the PR2's straight view), its backend and a context."""
    session = open_session("edge_of_view")
    world = session.world
    backend = make_backend("sim", world.copy(), session.profiles, BackendOptions(FaultPlan(), 0))
    return world, backend, SkillContext(world, "pr2", session.profiles["pr2"], backend)


@pytest.mark.sim
def test_a_scan_turns_the_camera_over_the_table_and_finds_what_lies_beyond_its_straight_view():
    world, backend, ctx = _edge_of_view()
    assert not backend.primitives("pr2").detect(None)  # neither part in the straight view
    for part in ("near_part", "right_part"):
        world.mark_missing(part)
    result = get_skill("scan").run(ctx, get_skill("scan").bind(ctx))
    assert result.ok, result.describe()
    for part in ("near_part", "right_part"):
        assert world.object(part).location.surface == "bench"  # type: ignore[union-attr]
        assert world.object_pose(part).distance(backend.scene.object_pose(part)) < 0.01


@pytest.mark.sim
def test_a_pick_that_looks_where_its_object_should_be_and_does_not_see_it_marks_it_missing():
    from robots.sim.disturbances import OUTSIDE, set_object_pose

    world, backend, ctx = _edge_of_view()
    set_object_pose(backend.scene, "right_part", Pose.from_xyz_yaw(*OUTSIDE, 0.04))  # unseen
    pick = get_skill("pick")
    result = pick.run(ctx, pick.bind(ctx, object="right_part"))
    assert result.failed_step == "redetect object", result.describe()
    assert isinstance(world.object("right_part").location, Missing)


@pytest.mark.sim
def test_parts_at_the_edges_of_the_view_are_picked_and_placed_without_a_replan():
    world, backend, _ = _edge_of_view()
    goal = parse_goal("near part on shelf and right part on shelf", world)
    result = Executor(world, backend, backend.profiles, seed=0).run(goal)
    assert result.ok and result.replans == 0, result.message
    for part in ("near_part", "right_part"):  # the physics agrees
        local = world.surface_pose("shelf").inverse() @ backend.scene.object_pose(part)
        assert world.surface("shelf").contains(*local.position[:2])


@pytest.mark.sim
def test_a_part_the_little_helpers_carried_gripper_hides_is_not_lost_and_is_picked():
    """After a drive the arm is in transport, its gripper before the fixed mast camera: a part
    it hides is not in view (the look says the arm is in the way), the belief keeps it, and the
    pick takes the arm home, sees it and picks it (4-robot warehouse floor, seed 2: part 7 was
    called missing)."""
    from skills.primitives import ViewStatus
    from tests.robots.sim_worlds import table_world, table_xy

    x, y = table_xy(1.213, 1.21)  # 21 cm ahead of the station point, 21 cm to its left
    world = table_world("little_helper", {"part": (x, y, (0.051, 0.091, 0.119), 0.5)}, height=0.66)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 2))
    prims = backend.primitives("r1")
    assert prims.move_arm_posture("transport").ok
    part = backend.scene.object_pose("part")
    assert not prims.in_view(part)
    assert prims.look_at(part) is ViewStatus.BLOCKED
    ctx = SkillContext(world, "r1", backend.profiles["little_helper"], backend)
    pick = get_skill("pick")
    result = pick.run(ctx, pick.bind(ctx, object="part"))
    assert result.ok, result.describe()
    assert isinstance(world.object("part").location, InGripper)
    assert prims.gripper_state().holding


@pytest.mark.sim
def test_a_part_seen_in_part_is_looked_at_again_with_the_arm_home(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A detection of only part of the part (the rest hidden) gives a pose that can be
    centimetres off (6-robot warehouse floor, seed 4: the PR2's head camera saw a part in part
    past its arm, 6 cm off; the fingers closed on nothing, a replan): one away from where the
    belief has it neither moves the belief (the step's perception) nor is grasped; the pick
    looks again with the arm home and takes that view. The views here are the real ones, marked
    partial and moved 6 cm as on that floor while the arm is not home; the rest is the physics."""
    from dataclasses import replace

    from tests.robots.sim_worlds import table_world, table_xy

    x, y = table_xy(1.2, 1.2)
    world = table_world("pr2", {"part": (x, y, (0.051, 0.091, 0.119), 0.5)}, height=0.66)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 2))
    prims = backend.primitives("r1")
    assert prims.move_arm_posture("transport").ok
    real_detect, real_posture = prims.detect, prims.move_arm_posture
    home: list[bool] = []

    def detect(surface: str | None = None) -> tuple[Detection, ...]:
        seen = real_detect(surface)
        if not any(home):  # the arm in front: in part, the pose off by the floor's 6 cm
            seen = tuple(
                replace(d, pose=Pose((0.06, 0.0, 0.0)) @ d.pose, partial=True) for d in seen
            )
        return seen

    def posture(name: ArmPosture, *, timeout_s: float = 5.0) -> MotionResult:
        home.append(name == "home")
        return real_posture(name, timeout_s=timeout_s)

    monkeypatch.setattr(prims, "detect", detect)
    monkeypatch.setattr(prims, "move_arm_posture", posture)
    ctx = SkillContext(world, "r1", backend.profiles["pr2"], backend)
    pick = get_skill("pick")
    result = pick.run(ctx, pick.bind(ctx, object="part"))
    assert result.ok, result.describe()
    assert any(home)  # looked again with the arm home
    assert backend.scene.object_pose("part").t[2] > 0.75  # lifted off the table (0.66 m high)
    assert prims.gripper_state().holding
