"""Navigation: both robots reach a station 5 m away, in about the time the route estimate gives;
the Little Helper never moves sideways; a base leaves a pose where it touches something; each
step of the state machine drives one control period; a robot in the way is waited for, then
driven past or round (the phases gone through say which), or, coming head on, its way driven
round; a detour is shortened on the way."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
import pytest
from scene_probes import base_velocity, set_posture
from worlds import two_robot_world

from domain.world.entities import Obstacle
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import get_profile
from robots.sim.base import routes, speed
from robots.sim.base.machine import SHORTER_M
from robots.sim.base.navigation import NavConfig, Navigation, NavStep, navigate, plan_legs
from robots.sim.base.obstacles import heading_for
from robots.sim.base.phases import Phase
from robots.sim.world.scene import Scene, build_scene
from skills.primitives import NavigationResult, NavStatus

DRIVE, WAIT, REROUTE, SHORTCUT = Phase.DRIVE, Phase.WAIT, Phase.REROUTE, Phase.SHORTCUT
SETTLE, DONE = Phase.SETTLE, Phase.DONE


def _goal(scene: Scene, robot_id: str, station: str) -> Pose:
    model = get_profile(scene.world.robots[robot_id].model).skill.model
    return model.base_at(scene.world.station(station).pose)


def _estimate_s(scene: Scene, robot_id: str, goal: Pose) -> float:
    profile = get_profile(scene.world.robots[robot_id].model)
    return routes.estimate(scene.world, profile, scene.base_pose(robot_id), goal).time_s


@pytest.mark.sim
def test_little_helper_arrives_without_moving_sideways() -> None:
    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    assert goal.distance(scene.base_pose("lh")) == pytest.approx(5.0)
    estimate = _estimate_s(scene, "lh", goal)
    sideways: list[float] = []

    def measure(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        sideways.append(abs(float(base_velocity(scene, "lh")[1])))

    result = navigate(scene, "lh", goal, timeout_s=60.0, on_step=measure)
    assert result.status is NavStatus.ARRIVED, result.detail
    assert result.position_error < 0.02
    assert result.heading_error < math.radians(2.0)
    assert len(sideways) > 1000
    assert max(sideways) < 0.01  # [m/s], measured at every physics step in the base frame
    assert scene.time == pytest.approx(estimate, rel=0.1)  # the estimate follows the driver


@pytest.mark.sim
def test_pr2_backs_out_and_goes_round_the_table() -> None:
    scene = build_scene(two_robot_world())
    set_posture(scene, "pr2", "transport")
    goal = _goal(scene, "pr2", "table_b_station")
    assert goal.distance(scene.base_pose("pr2")) == pytest.approx(5.0)
    estimate = _estimate_s(scene, "pr2", goal)
    result = navigate(scene, "pr2", goal, timeout_s=60.0)
    assert scene.time == pytest.approx(estimate, rel=0.1)  # backing out and turns included
    assert result.status is NavStatus.ARRIVED, result.detail
    assert result.position_error < 0.02
    assert result.heading_error < math.radians(2.0)
    assert scene.base_pose("pr2").distance(goal) < 0.02


@pytest.mark.sim
def test_boxes_stay_on_the_little_helpers_platform_while_driving() -> None:
    scene = build_scene(two_robot_world())
    before = scene.base_pose("lh").inverse() @ scene.object_pose("carried_box")
    navigate(scene, "lh", _goal(scene, "lh", "table_c_station"))
    after = scene.base_pose("lh").inverse() @ scene.object_pose("carried_box")
    assert after.distance(before) < 0.01


@pytest.mark.sim
def test_reports_blocked_when_something_drops_into_the_way() -> None:
    scene = build_scene(two_robot_world())
    body = scene.object_body("far_box")
    adr = scene.model.jnt_qposadr[scene.model.body_jntadr[body]]
    dropped: list[bool] = []

    def drop(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if data.time > 1.0 and not dropped:
            data.qpos[adr : adr + 7] = [4.0, 4.8, 0.05, 1, 0, 0, 0]
            data.qvel[model.jnt_dofadr[model.body_jntadr[body]] :][:6] = 0.0
            dropped.append(True)

    result = navigate(scene, "lh", _goal(scene, "lh", "table_c_station"), on_step=drop)
    assert result.status is NavStatus.BLOCKED
    assert "far_box" in result.detail
    assert scene.base_pose("lh").position[0] < 4.0 - 0.6


def test_no_path_to_a_goal_inside_a_table() -> None:
    scene = build_scene(two_robot_world())
    result = navigate(scene, "lh", Pose.from_xyz_yaw(7.45, 2.0, 0.0, 0.0))
    assert result.status is NavStatus.NO_PATH
    assert result.detail


@pytest.mark.sim
def test_times_out_with_a_tiny_budget() -> None:
    scene = build_scene(two_robot_world())
    result = navigate(scene, "lh", _goal(scene, "lh", "table_c_station"), timeout_s=1.0)
    assert result.status is NavStatus.TIMEOUT
    assert scene.time < 2.5


@pytest.mark.sim
def test_stops_on_the_way_once_the_callers_condition_holds() -> None:
    scene = build_scene(two_robot_world())
    start = scene.base_pose("lh")
    result = navigate(
        scene, "lh", _goal(scene, "lh", "table_c_station"), until=lambda: scene.time > 3.0
    )
    assert result.status is NavStatus.STOPPED
    assert 3.0 < scene.time < 6.0  # braked and stood still soon after
    assert scene.base_pose("lh").distance(start) > 0.2  # it had set off
    assert np.allclose(base_velocity(scene, "lh"), 0.0, atol=0.02)


def test_already_at_the_goal_does_not_move() -> None:
    scene = build_scene(two_robot_world())
    here = scene.base_pose("pr2")
    result = navigate(scene, "pr2", here)
    assert result.status is NavStatus.ARRIVED
    assert scene.time == 0.0


def _move_base(scene: Scene, robot_id: str, x: float, y: float) -> None:
    """Put a robot's base at (x, y) (test set-up, like dropping a box into the way)."""
    h = scene.robot(robot_id)
    scene.data.qpos[h.base_qpos] = [x, y, 0.0]
    scene.data.qvel[h.base_dof] = 0.0
    scene.data.ctrl[h.base_ctrl] = 0.0


@dataclass
class Trace:
    """The phases a navigation went through, each with the simulated seconds [s] it spent in
    them (braking to rest before a phase not counted), and the result."""

    phases: list[tuple[Phase, float]] = field(default_factory=list)
    result: NavigationResult | None = None

    def of(self, phase: Phase) -> list[float]:
        """The seconds of each time ``phase`` was gone through."""
        return [t for p, t in self.phases if p is phase]

    @property
    def order(self) -> list[Phase]:
        return [p for p, _ in self.phases]


def steps(scene: Scene, robot_id: str, goal: Pose, **kwargs: Any) -> Iterator[NavStep]:
    """The steps of a navigation to ``goal`` (as :func:`navigate` runs it), the last with the
    result."""
    with heading_for(scene, robot_id, goal):
        nav = Navigation(scene, robot_id, goal, NavConfig(), **kwargs)
        while True:
            step = nav.step()
            yield step
            if step.result is not None:
                return


def _trace(scene: Scene, robot_id: str, goal: Pose, **kwargs: Any) -> Trace:
    """Navigate step by step and record the phases (each step is one control period)."""
    trace, dt = Trace(), speed.CONTROL_DT
    for step in steps(scene, robot_id, goal, **kwargs):
        for k, phase in enumerate(step.phases):
            if not trace.phases or trace.phases[-1][0] is not phase:
                trace.phases.append((phase, 0.0))
            last = k == len(step.phases) - 1
            if last and step.result is None and not step.braking:
                p, t = trace.phases[-1]
                trace.phases[-1] = (p, t + dt)
        trace.result = step.result
    return trace


@pytest.mark.sim
def test_a_robot_that_stays_in_the_way_is_waited_for_briefly_then_driven_round() -> None:
    scene = build_scene(two_robot_world())
    moved: list[bool] = []

    def step_in(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if data.time > 1.0 and not moved:
            _move_base(scene, "pr2", 4.0, 5.0)  # onto the Little Helper's straight line
            moved.append(True)

    trace = _trace(scene, "lh", _goal(scene, "lh", "table_c_station"), on_step=step_in)
    # it stood still: no way past, a new route round the PR2
    assert trace.order == [DRIVE, WAIT, REROUTE, DRIVE, SETTLE, DONE]
    assert trace.of(WAIT)[0] == pytest.approx(NavConfig().still_s, abs=0.3)  # not all wait_s
    result = trace.result
    assert result is not None and result.status is NavStatus.ARRIVED, result
    assert scene.base_pose("pr2").distance(Pose.from_xyz_yaw(4.0, 5.0, 0.0, 0.0)) < 0.05


@pytest.mark.sim
def test_a_robot_crossing_the_way_is_waited_for_and_the_route_goes_on() -> None:
    scene = build_scene(two_robot_world())
    crossing: list[float] = []

    def cross(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if data.time > 1.0 and not crossing:
            crossing.append(data.time)
        if crossing:  # across the line at 0.5 m/s along +y (moved by hand: a passing robot)
            y = min(5.0 + 0.5 * (data.time - crossing[0]), 7.0)
            _move_base(scene, "pr2", 4.0, y)
            scene.data.qvel[scene.robot("pr2").base_dof[1]] = 0.5 if y < 7.0 else 0.0

    trace = _trace(scene, "lh", _goal(scene, "lh", "table_c_station"), on_step=cross)
    # the way ahead cleared: on along the first route, no new one round the PR2
    assert trace.order == [DRIVE, WAIT, DRIVE, SETTLE, DONE]
    result = trace.result
    assert result is not None and result.status is NavStatus.ARRIVED, result


@pytest.mark.sim
def test_a_robot_leaving_the_goal_is_waited_for_then_the_way_is_planned() -> None:
    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    x, y = float(goal.t[0]), float(goal.t[1])
    _move_base(scene, "pr2", x, y)  # standing where the Little Helper docks
    scene.data.qvel[scene.robot("pr2").base_dof[0]] = 0.5
    left: list[float] = []

    def leave(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if not left:  # the PR2 leaves at 0.5 m/s along +x (moved by hand: a leaving robot)
            px = x + 0.5 * data.time
            _move_base(scene, "pr2", min(px, 9.4), y)
            scene.data.qvel[scene.robot("pr2").base_dof[0]] = 0.5
            if px >= 9.4:
                left.append(data.time)

    trace = _trace(scene, "lh", goal, on_step=leave)
    assert trace.order == [Phase.WAIT_FOR_WAY, DRIVE, SETTLE, DONE]
    result = trace.result
    assert result is not None and result.status is NavStatus.ARRIVED, result


@pytest.mark.sim
def test_every_step_drives_one_control_period_until_the_result() -> None:
    scene = build_scene(two_robot_world())
    times = [scene.time]
    for step in steps(scene, "lh", _goal(scene, "lh", "table_c_station"), timeout_s=3.0):
        times.append(scene.time)
        if step.result is not None:
            assert step.phase is Phase.FAILED and step.result.status is NavStatus.TIMEOUT
    periods = np.diff(times[:-1])  # the last step brakes to rest and makes the result
    assert np.allclose(periods, speed.CONTROL_DT)
    assert len(periods) > 100


def test_routes_go_round_where_a_driving_robot_is_going() -> None:
    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    straight = plan_legs(scene, "lh", goal, NavConfig())
    assert straight.ok, straight.detail
    ahead = Pose.from_xyz_yaw(4.0, 5.0, 0.0, 0.0)  # on the Little Helper's straight line
    with heading_for(scene, "pr2", ahead):
        round_it = plan_legs(scene, "lh", goal, NavConfig())
    assert round_it.ok, round_it.detail
    along = [leg.at(a) for leg in round_it.legs for a in np.linspace(0.0, leg.length, 100)]
    # the route keeps the Little Helper's side (0.36 m) clear of the PR2's there (0.325 m)
    assert min(float(np.hypot(p[0] - 4.0, p[1] - 5.0)) for p in along) > 0.36 + 0.325
    again = plan_legs(scene, "lh", goal, NavConfig())  # it arrived or gave up: as before
    assert again.ok
    assert [len(leg.points) for leg in again.legs] == [len(leg.points) for leg in straight.legs]


def test_a_robot_that_stands_on_the_goal_is_no_path_at_once() -> None:
    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    _move_base(scene, "pr2", float(goal.t[0]), float(goal.t[1]))
    result = navigate(scene, "lh", goal)
    assert result.status is NavStatus.NO_PATH and "near 'pr2'" in result.detail
    assert result.in_way == ("pr2",) and not result.boxed_in  # the same, as values
    assert scene.time == 0.0  # it does not move: no waiting


@pytest.mark.sim
def test_a_little_helper_stopped_against_a_pillar_backs_out_of_the_contact_and_arrives() -> None:
    world = two_robot_world()
    pillar = Pose.from_xyz_yaw(2.249, 5.0, 0.0, 0.0)  # 1 mm into the Little Helper's front edge
    world.add_obstacle(Obstacle("pillar", "pillar", (0.3, 0.3, 2.0), pillar))
    scene = build_scene(world)
    scene.step(50)
    assert any(
        "pillar" in (scene.model.geom(int(g)).name for g in c.geom) for c in scene.data.contact
    )
    plan = plan_legs(scene, "lh", _goal(scene, "lh", "table_c_station"), NavConfig())
    assert plan.ok, plan.detail
    assert plan.legs[0].sign < 0 and plan.legs[0].depart  # backwards, out of the contact
    result = navigate(scene, "lh", _goal(scene, "lh", "table_c_station"))
    assert result.status is NavStatus.ARRIVED, result.detail


@pytest.mark.sim
def test_a_robot_about_to_drive_across_the_way_is_given_way_before_it_is_in_it() -> None:
    # The PR2 drives along y = 4; the Little Helper ("lh", the lesser id: it has the way)
    # crosses that line at x = 5 at 1 m/s (moved by hand), timed to meet it. The PR2 waits
    # while the Little Helper is still beside the way (not yet in the strip it drives along).
    scene = build_scene(two_robot_world())
    _move_base(scene, "lh", 5.0, 0.8)
    scene.data.qpos[scene.robot("pr2").base_qpos] = [2.0, 4.0, 0.0]
    mujoco.mj_forward(scene.model, scene.data)
    where: list[float] = []  # the Little Helper's y when the PR2 began to wait
    start: list[float] = []
    gaps: list[float] = []

    def cross(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        pr2 = scene.base_pose("pr2")
        if not start and pr2.position[0] > 3.0:
            start.append(data.time)
        if start:
            y = min(0.8 + 1.0 * (data.time - start[0]), 7.5)
            _move_base(scene, "lh", 5.0, y)
            scene.data.qvel[scene.robot("lh").base_dof[1]] = 1.0 if y < 7.5 else 0.0
        gaps.append(pr2.distance(scene.base_pose("lh")))

    goal = Pose.from_xyz_yaw(8.0, 4.0, 0.0, 0.0)
    for step in steps(scene, "pr2", goal, on_step=cross):
        if WAIT in step.phases and not where:
            where.append(float(scene.base_pose("lh").position[1]))
        result = step.result
    assert result is not None and result.status is NavStatus.ARRIVED, result
    assert where, "the PR2 never waited"
    assert where[0] < 4.0 - 1.0  # beside the way still: seen coming, not found in the way
    assert min(gaps) > 0.9  # the two bases' centres; they touch below about 0.7 m


@pytest.mark.sim
def test_a_route_round_a_robot_that_has_left_is_shortened_on_the_way() -> None:
    # A wall across the hall at x = 3.5 with a door on the Little Helper's line (y 4.2-5.8) and
    # a way round at the top. The PR2 stands in the door, so the route goes round the top (8 m,
    # not 5.4 m); once the PR2 has driven off, the Little Helper takes the door after all.
    world = two_robot_world()
    wall = (0.2, 4.2, 1.0), Pose.from_xyz_yaw(3.5, 2.1, 0.0, 0.0)
    world.add_obstacle(Obstacle("wall_low", "wall", *wall))
    world.add_obstacle(
        Obstacle("wall_high", "wall", (0.2, 0.6, 1.0), Pose.from_xyz_yaw(3.5, 6.1, 0.0, 0.0))
    )
    scene = build_scene(world)
    _move_base(scene, "pr2", 3.5, 5.0)
    at_wall: list[float] = []  # the Little Helper's y where it crosses x = 3.5

    def leave(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if 1.5 < data.time < 1.6:
            _move_base(scene, "pr2", 9.5, 0.6)  # it drove off (moved by hand)
        p = scene.base_pose("lh").position
        if abs(p[0] - 3.5) < 0.05 and not at_wall:
            at_wall.append(float(p[1]))

    trace = _trace(scene, "lh", _goal(scene, "lh", "table_c_station"), on_step=leave)
    result = trace.result
    assert result is not None and result.status is NavStatus.ARRIVED, result
    assert trace.order == [DRIVE, SHORTCUT, DRIVE, SETTLE, DONE]  # round the top, then the door
    assert at_wall and 4.2 < at_wall[0] < 5.8


@pytest.mark.sim
def test_a_detour_that_costs_turns_more_than_length_is_left_once_its_robot_has_gone() -> None:
    # The PR2 stands beside the Little Helper's straight way to table C: the route round it is
    # hardly longer (under the 1.5 m a length rule asks) but stops to turn in place; once the
    # PR2 has driven off (1 s in), the Little Helper takes the straight way and arrives within
    # 15% of the route estimate's time on the empty floor.
    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    estimate = _estimate_s(scene, "lh", goal)
    straight = plan_legs(scene, "lh", goal, NavConfig())
    _move_base(scene, "pr2", 4.0, 5.3)
    detour = plan_legs(scene, "lh", goal, NavConfig())
    assert detour.ok and detour.length < straight.length + SHORTER_M
    assert detour.legs[0].stop  # a sharp bend round the PR2

    def leave(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if 1.0 < data.time < 1.1:
            _move_base(scene, "pr2", 9.5, 0.6)  # it drove off (moved by hand)

    trace = _trace(scene, "lh", goal, on_step=leave)
    assert trace.result is not None and trace.result.status is NavStatus.ARRIVED, trace.result
    assert SHORTCUT in trace.order
    assert scene.time < 1.15 * estimate  # kept round where the PR2 stood: 1.23x


@pytest.mark.sim
def test_a_robot_that_waits_for_a_way_round_another_still_waits_for_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # no way round the PR2 in its way while others move: the Little Helper waits for a way,
    # and still for the PR2, which (waiting for it too) waits on rather than drives round at
    # the same time (on a generated floor of six robots, seed 1, both drove round together)
    import robots.sim.base.machine as machine
    from robots.sim.base.legs import LegPlan, LegStatus
    from robots.sim.base.obstacles import wait_for, yields_to
    from robots.sim.base.phases import Event, Used

    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    with heading_for(scene, "lh", goal):
        nav = Navigation(scene, "lh", goal, NavConfig())
        monkeypatch.setattr(machine, "plan_legs", lambda *a: LegPlan(LegStatus.NO_ROUTE))
        monkeypatch.setattr(machine.ahead, "others_moving", lambda *a: True)
        monkeypatch.setattr(machine, "free_but_for", lambda *a: False)  # others leave none
        nav._blocker = "pr2"
        wait_for(scene, "pr2", "lh")
        assert nav._reroute() is Event.NO_ROUTE_YET
        nav._enter(Phase.WAIT_FOR_WAY, Used())
        assert yields_to(scene, "pr2", "lh")  # the PR2 waits on
        nav._enter(DRIVE, Used())  # a way found: it no longer waits for the PR2
        assert not yields_to(scene, "pr2", "lh")
        # but where the PR2 is what leaves no way (there is one without it), the PR2 does not
        # wait on: it may drive round (on a generated floor of six robots, seed 25, a PR2 on a
        # Little Helper's way in to its station waited on until that drive failed)
        monkeypatch.setattr(machine, "free_but_for", lambda *a: True)
        nav._waited_way = False
        nav._enter(Phase.WAIT, Used())
        wait_for(scene, "lh", "pr2")
        assert yields_to(scene, "pr2", "lh")  # both stand: the PR2 waits on
        nav._enter(Phase.REROUTE, Used())
        assert nav._reroute() is Event.NO_ROUTE_YET
        nav._enter(Phase.WAIT_FOR_WAY, Used())
        assert not yields_to(scene, "pr2", "lh")
        wait_for(scene, "pr2", None)


@pytest.mark.sim
def test_a_robot_that_sets_out_round_another_giving_way_to_it_is_still_given_way() -> None:
    # The Little Helper (the lesser id: it has the way) waited for the PR2 standing in its way,
    # which gives way to it; it sets out round the PR2: the PR2 waits on while it drives round,
    # until it stops driving round (on a generated floor of four robots, seed 12, the PR2 saw
    # it stand as it set out, drove round at the same time and waited 4.8 s for it again)
    from robots.sim.base.obstacles import wait_for, yields_to
    from robots.sim.base.phases import Event, Used

    scene = build_scene(two_robot_world())
    goal = _goal(scene, "lh", "table_c_station")
    with heading_for(scene, "lh", goal):
        nav = Navigation(scene, "lh", goal, NavConfig())
        wait_for(scene, "pr2", "lh")
        nav._blocker = "pr2"
        nav._enter(Phase.WAIT, Used())
        wait_for(scene, "lh", "pr2")
        assert yields_to(scene, "pr2", "lh")  # both stand: the PR2 waits on
        nav._enter(Phase.REROUTE, Used())
        assert nav._reroute() is Event.ROUTE_FOUND
        nav._enter(DRIVE, Used())  # it sets out round the PR2 (not waiting for it now)
        assert yields_to(scene, "pr2", "lh")
        nav._enter(Phase.SETTLE, Used())  # its way round is over
        assert not yields_to(scene, "pr2", "lh")
        wait_for(scene, "pr2", None)


def _driving_at(scene: Scene, robot_id: str, x: float, y: float, vx: float) -> None:
    """Put a robot's base at (x, y), driving along x at ``vx`` [m/s] (as seen by the others)."""
    _move_base(scene, robot_id, x, y)
    scene.data.qvel[scene.robot(robot_id).base_dof[0]] = vx
    mujoco.mj_forward(scene.model, scene.data)


@pytest.mark.sim
def test_a_robot_does_not_give_way_standing_where_the_other_is_going() -> None:
    # The Little Helper (the lesser id: it has the way) drives at the PR2 along y = 4; the PR2,
    # driving towards it, gives way to it, unless the Little Helper is going to where the PR2
    # stands: stopping there would keep it from its goal (on a generated floor of six robots,
    # seed 1, a PR2 stood 10 s on the spot a Little Helper drove to wait at, waiting for it)
    from robots.sim.base.obstacles import crossing, wait_for, yields_to

    scene = build_scene(two_robot_world())
    _driving_at(scene, "pr2", 4.0, 4.0, 0.0)
    _driving_at(scene, "lh", 6.0, 4.0, -0.5)
    ahead = [(0.5 * k, Pose.from_xyz_yaw(4.0 + 0.25 * k, 4.0, 0.0, 0.0)) for k in range(1, 11)]
    far = Pose.from_xyz_yaw(1.0, 1.0, 0.0, 0.0)
    with heading_for(scene, "lh", far):
        assert crossing(scene, "pr2", ahead, 0.15) == "lh"
        wait_for(scene, "lh", "pr2")
        assert yields_to(scene, "pr2", "lh")
        wait_for(scene, "lh", None)
    beside = Pose.from_xyz_yaw(4.6, 4.1, 0.0, math.pi)  # next to where the PR2 stands
    with heading_for(scene, "lh", beside):
        assert crossing(scene, "pr2", ahead, 0.15) is None
        wait_for(scene, "lh", "pr2")
        assert not yields_to(scene, "pr2", "lh")  # it drives round instead of waiting on
        wait_for(scene, "lh", None)


def _along_x(scene: Scene, robot_id: str, y: float, vx: float) -> Callable[[float], list[Pose]]:
    """The way ahead of a robot driven by hand along y = ``y`` at ``vx`` [m/s], as its
    navigation would announce it (:func:`robots.sim.base.obstacles.going_along`)."""

    def way(ahead_m: float) -> list[Pose]:
        x = float(scene.base_pose(robot_id).position[0])
        step = math.copysign(0.15, vx)
        yaw = 0.0 if vx > 0 else math.pi
        n = int(ahead_m / 0.15) + 1
        return [Pose.from_xyz_yaw(x + step * k, y, 0.0, yaw) for k in range(n)]

    return way


@pytest.mark.sim
def test_a_robot_giving_way_to_one_that_comes_head_on_drives_round_its_way() -> None:
    # In an empty hall the PR2 drives along y = 4; the Little Helper ("lh", the lesser id: it
    # has the way) comes head on along that line at 0.5 m/s (moved by hand, announcing its
    # way). Waiting would stand in its way (it would stop, stand and drive round: on a
    # generated floor of four robots, seed 12, a PR2 waited 8 s so): the PR2 drives on round
    # its way, without a wait, and keeps clear of it.
    from worlds import add_robot

    from robots.sim.base.obstacles import going_along

    world = World("hall")
    world.floor = (10.0, 8.0)
    add_robot(world, "pr2", "pr2", Pose.from_xyz_yaw(1.5, 4.0, 0.0, 0.0))
    add_robot(world, "lh", "little_helper", Pose.from_xyz_yaw(9.0, 7.0, 0.0, math.pi))
    scene = build_scene(world)
    gaps: list[float] = []
    start: list[float] = []

    def come(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if data.time < 0.5:
            return
        if not start:
            start.append(data.time)
        x = max(7.0 - 0.5 * (data.time - start[0]), 0.8)
        _move_base(scene, "lh", x, 4.0)
        scene.data.qpos[scene.robot("lh").base_qpos[2]] = math.pi
        scene.data.qvel[scene.robot("lh").base_dof[0]] = -0.5 if x > 0.8 else 0.0
        gaps.append(scene.base_pose("pr2").distance(scene.base_pose("lh")))

    going_along(scene, "lh", _along_x(scene, "lh", 4.0, -0.5))
    try:
        trace = _trace(scene, "pr2", Pose.from_xyz_yaw(8.5, 4.0, 0.0, 0.0), on_step=come)
    finally:
        going_along(scene, "lh", None)
    assert trace.result is not None and trace.result.status is NavStatus.ARRIVED, trace.result
    assert SHORTCUT in trace.order and WAIT not in trace.order, trace.order
    assert min(gaps) > 0.9  # the two bases' centres; they touch below about 0.7 m


@pytest.mark.sim
def test_a_robot_that_stopped_right_beside_another_may_depart_away_or_along_but_not_nearer() -> (
    None
):
    # The PR2 stands 3 cm beside the Little Helper's flank (inside the 5 cm the watch keeps):
    # a departure leg along the flank, or away from it, is free; one towards the PR2 is not,
    # nor one that turns in place first (its corners sweep out of its flanks), nor any way that
    # is no departure (on a generated floor of six robots, seed 25, two robots each stood within
    # 5 cm of the other: each way out was "in the way", and neither could move; on seed 21 one
    # drove on mid-route that close to another, and touched it)
    from robots.sim.base.drive import WATCH_MARGIN
    from robots.sim.base.obstacles import first_in_way

    scene = build_scene(two_robot_world())
    half_lh = scene.robot("lh").profile.footprint[1] / 2
    half_pr2 = scene.robot("pr2").profile.footprint[1] / 2
    _move_base(scene, "pr2", 1.5, 5.0 + half_lh + 0.03 + half_pr2)
    mujoco.mj_forward(scene.model, scene.data)

    def way(dx: float, dy: float) -> list[Pose]:
        return [Pose.from_xyz_yaw(1.5 + dx * k, 5.0 + dy * k, 0.0, 0.0) for k in range(8)]

    def in_way(poses: list[Pose], departing: bool = True) -> str | None:
        hit = first_in_way(scene, "lh", poses, WATCH_MARGIN, departing=departing)
        return None if hit is None else hit[0]

    assert in_way(way(0.15, 0.0)) is None  # along
    assert in_way(way(0.0, -0.05)) is None  # away
    assert in_way(way(0.0, 0.02)) == "pr2"  # nearer
    assert in_way(way(0.15, 0.0), departing=False) == "pr2"  # along, but no departure
    # away, but turned in place first: its corners sweep through where the PR2 stands
    turned = [Pose.from_xyz_yaw(1.5, 5.0 - 0.15 * k, 0.0, -math.pi / 2) for k in range(3, 10)]
    assert in_way([Pose.from_xyz_yaw(1.5, 5.0, 0.0, 0.0), *turned]) == "pr2"
