"""The skill primitives of one robot in a MuJoCo scene (implements skills.primitives.Primitives).

Every motion goes through the physics: joint references to the position servos, gripper
targets and force limits, base velocities (navigation). Nothing is welded or teleported.
Timeouts bound simulated time; motion planning additionally has a wall-clock budget.

``on_step(model, data)``, if given, runs after every physics step (video frames, monitors).

Base hold: the bases are slides driven by velocity servos, so with zero velocity commands the
reaction of a fast arm motion makes them creep (mm per motion). While the arm primitives run,
the base velocity servos hold the base pose of the last stop (proportional gain
``BASE_HOLD_GAIN``, capped): brakes and wheel friction on the real robots. ``navigate`` hands
the base to the navigation controller and parks it again where it arrives.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.profiles import DepthSensor
from robots.sim.arm import approach, gripper
from robots.sim.arm.binding import FreeJoints, arm_io, free_joints, gripper_io, wrist_sensor
from robots.sim.arm.cartesian import CartesianLimits, cartesian_move
from robots.sim.arm.collision import CollisionChecker
from robots.sim.arm.ik import IKResult, IKSolver, QPSolver
from robots.sim.arm.planner import ArmPlanner, PlannerName, time_parameterize
from robots.sim.arm.tracking import TrackEnd, track
from robots.sim.base import navigation
from robots.sim.sensing import gaze, perception
from robots.sim.sensing.depth_renderer import depth_renderer
from robots.sim.sensing.images import ImagePerception
from robots.sim.sensing.images import Target as ImageTarget
from robots.sim.world.scene import Scene
from skills.primitives import (
    Approach,
    ArmPosture,
    CartesianResult,
    Detection,
    Frame,
    GripperState,
    MotionResult,
    MotionStatus,
    NavigationResult,
    ViewStatus,
)

log = logging.getLogger(__name__)

StepHook = Callable[[mujoco.MjModel, mujoco.MjData], None]
Perception = Literal["images", "geometric"]
PERCEPTION: tuple[Perception, ...] = ("images", "geometric")
BASE_HOLD_GAIN = 5.0  # [1/s]: velocity command per unit of base pose error
BASE_HOLD_CAP = np.array([0.05, 0.05, 0.1])  # [m/s, m/s, rad/s]
LOOK_SAMPLES = 8  # head configurations checked against the arm on the way of a look
SELF_HIDE_TOL = 1e-3  # [m] a hit this close to the point looked at is the point's own surface


IK_ATTEMPTS = 12  # IK solves from different starts before a target counts as out of reach: at 6,
# 4 PR2 places of 16 generated floors found no clear solution (each in collision, its approach
# blocked, or none converged), and 10 more solves found one for each of the two tried (4 robots
# seeds 12 and 14)


class SimPrimitives:
    """Primitives of robot ``robot_id`` in ``scene``.

    seed: perception noise and IK restarts; ik_solver: QP back end of move_arm's IK (the
    Cartesian motion always uses daqp: one small QP per control period); planner: OMPL planner;
    plan_timeout_s: wall-clock planning budget [s]; speed: fraction of the joint velocity
    limits used by planned motions; perception: ``images`` (detections from rendered depth
    images, :mod:`robots.sim.sensing.images`) or ``geometric`` (true poses through field of view,
    occlusion rays and noise, :mod:`robots.sim.sensing.perception`).
    """

    def __init__(
        self,
        scene: Scene,
        robot_id: str,
        *,
        seed: int = 0,
        ik_solver: QPSolver = "clarabel",
        planner: PlannerName = "rrtconnect",
        plan_timeout_s: float = 1.0,
        speed: float = 0.5,
        on_step: StepHook | None = None,
        perception: Perception = "geometric",
    ) -> None:
        self.scene, self.robot_id = scene, robot_id
        self.model, self.data = scene.model, scene.data
        self.handle = scene.robot(robot_id)
        self.arm = arm_io(self.handle)
        self.grip = gripper_io(self.model, self.handle)
        self.sensor = wrist_sensor(self.handle)
        tool = self.handle.name(self.handle.profile.tool_site)
        self.ik = IKSolver(self.model, tool, self.arm.joints, solver=ik_solver)
        self.ik_cart = IKSolver(self.model, tool, self.arm.joints, solver="daqp", max_step=0.05)
        grip_body = self.handle.name(self.handle.profile.gripper_body)
        self.checker = CollisionChecker(self.model, self.arm.joints, tool, grip_body, seed=seed)
        self.planner = ArmPlanner(self.checker, planner=planner, seed=seed)
        self.plan_timeout_s, self.speed = plan_timeout_s, speed
        self.rng = np.random.default_rng(seed)
        self.on_step = on_step
        self.attached: tuple[str, Pose, tuple[float, float, float]] | None = None
        self._kin = mujoco.MjData(self.model)
        self._kin_valid = False
        self._aim = mujoco.MjData(self.model)  # scratch of the camera's aim
        self._solvers: dict[FreeJoints, IKSolver] = {"arm": self.ik}
        self.gaze = gaze.camera_gaze(self.model, self.handle)
        self.cameras = self._find_cameras()  # perception's camera ids, main camera first
        self.perception = perception
        self.eyes: ImagePerception | None = None
        if perception == "images":
            renderer = depth_renderer(scene, self.model)
            self.eyes = ImagePerception(self.model, renderer, np.random.default_rng(seed))
        self.park()

    # stepping ------------------------------------------------------------------------------
    def park(self) -> None:
        """Hold the base where it is now during the following arm primitives."""
        self._hold = self.data.qpos[self.handle.base_qpos].copy()

    def hold_base(self) -> None:
        """Servo the base towards its parked pose (this tick's command; idle robots)."""
        err = self._hold - self.data.qpos[self.handle.base_qpos]
        self.data.ctrl[self.handle.base_ctrl] = np.clip(
            BASE_HOLD_GAIN * err, -BASE_HOLD_CAP, BASE_HOLD_CAP
        )

    def step(self) -> None:
        """One physics step with the base held, then the hook."""
        err = self._hold - self.data.qpos[self.handle.base_qpos]
        cmd = np.clip(BASE_HOLD_GAIN * err, -BASE_HOLD_CAP, BASE_HOLD_CAP)
        self.data.ctrl[self.handle.base_ctrl] = cmd
        if self.scene.in_lockstep(self.robot_id):  # the dispatcher steps the physics
            self.scene.lockstep.tick(self.robot_id)  # type: ignore[union-attr]
            return
        mujoco.mj_step(self.model, self.data)
        if self.on_step is not None:
            self.on_step(self.model, self.data)

    # sensing -------------------------------------------------------------------------------
    def _kinematics(self) -> mujoco.MjData:
        """A private MjData with the current joints and forward kinematics (and cameras) done,
        computed again only when the joints moved (read it, never write it)."""
        if not self._kin_valid or not np.array_equal(self._kin.qpos, self.data.qpos):
            self._kin.qpos[:] = self.data.qpos
            mujoco.mj_kinematics(self.model, self._kin)
            mujoco.mj_camlight(self.model, self._kin)
            self._kin_valid = True
        return self._kin

    def _scratch(self) -> mujoco.MjData:
        """A private MjData with the current joints, for kinematic what-ifs."""
        self._aim.qpos[:] = self.data.qpos
        return self._aim

    def tool_pose(self) -> Pose:
        d = self._kinematics()
        s = self.handle.tool_site
        return Pose.from_rotation(d.site_xmat[s].reshape(3, 3), d.site_xpos[s])

    def base_pose(self) -> Pose:
        x, y, yaw = self.data.qpos[self.handle.base_qpos]
        return Pose.from_xyz_yaw(float(x), float(y), 0.0, float(yaw))

    def detect(self, surface: str | None = None) -> tuple[Detection, ...]:
        """Objects seen by any of the robot's cameras (see :mod:`robots.sim.sensing.perception`)."""
        d = self._kinematics()
        if self.eyes is not None:
            return self._detect_in_images(d, surface)
        targets = []
        for oid, body in self.scene.object_bodies.items():
            sx, sy, sz = self.scene.world.objects[oid].size
            targets.append(perception.Target(oid, body, (sx / 2, sy / 2, sz / 2)))
        cams = [perception.Camera(c) for c in self.cameras]
        return perception.detect(
            self.model,
            d,
            cams,
            targets,
            self._own_bodies,
            self._surface_geoms(),
            self.rng,
            surface=surface,
        )

    def _detect_in_images(self, d: mujoco.MjData, surface: str | None) -> tuple[Detection, ...]:
        """Detections from the depth images of the robot's cameras."""
        assert self.eyes is not None
        m, targets = self.model, []
        for oid, body in self.scene.object_bodies.items():
            first, count = int(m.body_geomadr[body]), int(m.body_geomnum[body])
            size = self.scene.world.objects[oid].size
            targets.append(ImageTarget(oid, tuple(range(first, first + count)), size))
        own = [int(g) for g in self.handle.geom_ids]  # the self-filter: the robot's own body
        seen = self.eyes.detect(d, self._depth_cameras(), targets, self._surface_geoms(), own)
        return tuple(x for x in seen if surface is None or x.surface == surface)

    def _depth_cameras(self) -> list[tuple[int, DepthSensor]]:
        """The cameras of image perception with their sensors: the main and other fixed
        cameras (Kinect class), then the wrist camera (close range)."""
        p = self.handle.profile
        out = [(c, p.depth_sensor) for c in self.cameras]
        wrist = mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_CAMERA, self.handle.name(p.wrist_camera)
        )
        return out + ([(int(wrist), p.wrist_sensor)] if wrist >= 0 else [])

    def in_view(self, target: Pose) -> bool:
        """Whether ``target``'s position lies in the field of view of one of the robot's
        cameras and, with image perception, is not hidden behind the robot's own body or what
        it holds (the images see the arm: a part behind the gripper is not in them)."""
        return any(self._sees(self._kinematics(), c, target.t) for c in self.cameras)

    def in_plain_view(self, target: Pose, size: tuple[float, float, float]) -> bool:
        """Whether a box of ``size`` (x, y, z) [m] at ``target`` would be seen whole: its centre
        in view (:meth:`in_view`) and, with image perception, none of its sample points (centre
        and corners pulled 20 % in) behind the robot's own body for a camera that frames it.
        Where the arm hides a part of it, the images may not show it: not seeing it there says
        nothing about whether it is there."""
        if self.eyes is None:
            return self.in_view(target)
        d, half = self._kinematics(), 0.8 * np.asarray(size) / 2
        signs = np.array([(a, b, c) for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])
        points = np.vstack([target.t, (signs * half) @ target.rotation.T + target.t])  # (9, 3)
        return any(
            self._sees(d, c, target.t)
            and not any(self._hidden_by_self(d, c, p, True) for p in points)
            for c in self.cameras
        )

    @functools.cached_property
    def _own_bodies(self) -> frozenset[int]:
        """The ids of the robot's own bodies."""
        return frozenset(int(b) for b in self.handle.body_ids)

    def _framed(self, target: Pose) -> bool:
        """Whether ``target``'s position lies in the field of view of one of the cameras."""
        d, point = self._kinematics(), target.t
        return any(
            perception.in_view(self.model, d, perception.Camera(c), point) for c in self.cameras
        )

    def _sees(
        self, d: mujoco.MjData, cam: int, point: NDArray[np.float64], held: bool = True
    ) -> bool:
        """Whether camera ``cam`` (kinematics of ``d`` current) frames ``point`` (3,) and, with
        image perception, the robot's own geoms (and, if ``held``, its held object) do not
        hide it."""
        if not perception.in_view(self.model, d, perception.Camera(cam), point):
            return False
        return self.eyes is None or not self._hidden_by_self(d, cam, point, held)

    def _hidden_by_self(
        self, d: mujoco.MjData, cam: int, point: NDArray[np.float64], held: bool
    ) -> bool:
        """Whether the first thing on the ray from camera ``cam`` to ``point`` (3,), short of
        it, is the robot's own body or (``held``) the object it holds."""
        eye = d.cam_xpos[cam]
        ray = np.asarray(point, dtype=float) - eye
        dist = float(np.linalg.norm(ray))
        if dist < 1e-6:
            return False
        g, t = perception.first_hit(self.model, d, eye, ray / dist, frozenset())
        if g < 0 or t >= dist - SELF_HIDE_TOL:
            return False
        body = int(self.model.geom_bodyid[g])
        if body in self._own_bodies:
            return True
        return (
            held and self.attached is not None and body == self.scene.object_body(self.attached[0])
        )

    def look_at(self, target: Pose, *, timeout_s: float = 2.0) -> ViewStatus:
        """Servo the joints that carry the main camera (the PR2's head pan and tilt; none on a
        fixed camera) to point it at ``target``'s position (:mod:`robots.sim.sensing.gaze`),
        wait until they settle (at most ``timeout_s`` of simulated time), then whether the point
        is in view of one of the robot's cameras (:meth:`in_view`; BLOCKED: not, and the head
        stopped short of its aim not to touch the arm, or the point is framed but the robot's
        own arm hides it: a fixed camera behind the arm)."""
        blocked = False
        if not self.gaze.fixed:
            q0 = self.data.qpos[self.gaze.qadr].copy()
            q1 = gaze.aim(self.model, self._scratch(), self.gaze, target.t)
            q = self._clear_turn(q0, q1)
            blocked = not np.allclose(q, q1)
            self.data.ctrl[self.gaze.ctrl] = q
            self._settle_extras(timeout_s)
        if self.in_view(target):
            return ViewStatus.IN_VIEW
        if blocked or self._framed(target):  # framed but hidden: the arm is in the way
            return ViewStatus.BLOCKED
        return ViewStatus.OUT_OF_VIEW

    def could_see(self, base: Pose, target: Pose) -> bool:
        """Whether ``target``'s position would be in view with the base at ``base`` (a floor
        pose), torso and arm in the home posture and the camera turned to it (the pick's look
        from its dock), not hidden behind the robot's own body there (image perception: what
        the images would frame). A kinematic check: the simulation is not touched, the head's
        contacts with the arm are not checked, nor what it holds now (it will have put it down)."""
        point = np.asarray(target.position, dtype=float)
        d, h = self._scratch(), self.handle
        d.qpos[h.base_qpos] = (base.position[0], base.position[1], base.yaw)
        d.qpos[h.arm_qpos] = h.profile.arm_posture("home")
        home = h.profile.posture("home")
        for j, adr in zip(h.profile.extra_joints, h.extra_qpos, strict=True):
            d.qpos[adr] = home.get(j, d.qpos[adr])
        gaze.aim(self.model, d, self.gaze, point)  # leaves d at the aimed configuration
        return any(self._sees(d, c, point, held=False) for c in self.cameras)

    def _clear_turn(self, q0: NDArray[np.float64], q1: NDArray[np.float64]) -> NDArray[np.float64]:
        """How far (k,) the camera joints may turn on the way from ``q0`` towards ``q1`` before
        the head would touch the arm or what it holds (a contact the arm's collision model
        does not have at ``q0``), checked at ``LOOK_SAMPLES`` points of the way."""
        qpos, arm = self.data.qpos.copy(), self.arm.q(self.data)
        self.checker.sync(qpos)
        before = set(self.checker.colliding_pairs(arm))
        reached = q0
        for s in np.linspace(0.0, 1.0, LOOK_SAMPLES + 1)[1:]:
            qpos[self.gaze.qadr] = q0 + s * (q1 - q0)
            self.checker.sync(qpos)
            if set(self.checker.colliding_pairs(arm)) - before:
                break
            reached = qpos[self.gaze.qadr].copy()
        self.checker.sync(self.data.qpos)
        return reached

    def _find_cameras(self) -> list[int]:
        """The robot's perception cameras, main camera first: every camera on the robot except
        those on the arm (the wrist camera's view depends on the arm), e.g. a platform camera."""
        fixed = np.isin(self.model.cam_bodyid, self.handle.body_ids) & ~np.isin(
            self.model.cam_bodyid, self.handle.arm_body_ids
        )
        rest = [int(c) for c in np.flatnonzero(fixed) if int(c) != self.handle.camera]
        return [self.handle.camera, *rest]

    def _surface_geoms(self) -> dict[int, str]:
        """Geom id -> surface id, for tables and robot platforms."""
        out = {}
        for sid, s in self.scene.world.surfaces.items():
            name = sid if s.carried_by is None else f"{s.carried_by}/platform:{sid}"
            g = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)
            if g >= 0:
                out[g] = sid
        return out

    def gripper_state(self) -> GripperState:
        return gripper.state(self.model, self.data, self.grip)

    # arm -----------------------------------------------------------------------------------
    def move_arm(
        self, target: Pose, *, timeout_s: float = 5.0, then: Approach | None = None
    ) -> MotionResult:
        """IK (arm joints only, base fixed; with ``then``, a solution the approach can start
        from: :mod:`robots.sim.arm.approach`), OMPL plan, then tracking by the servos."""
        goal = self._ik_goal(target, then)
        if isinstance(goal, str):
            return MotionResult(MotionStatus.NO_IK, goal)
        return self.move_joints(goal, timeout_s=timeout_s)

    def solve_ik(self, target: Pose, free: FreeJoints = "arm") -> IKResult:
        """IK of the tool for ``target`` (world) moving the ``free`` joints (arm only, or with the
        base planar joints and / or the torso); the simulation is not touched."""
        if free not in self._solvers:
            joints = free_joints(self.handle, free)
            self._solvers[free] = IKSolver(self.model, self.ik.site, joints, solver=self.ik.solver)
        return self._solvers[free].solve(target, self.data.qpos.copy(), rng=self.rng)

    def _ik_goal(
        self, target: Pose, then: Approach | None = None, attempts: int = IK_ATTEMPTS
    ) -> NDArray[np.float64] | str:
        """A collision-free IK solution (k,) for ``target`` (from which ``then`` is clear), or
        why there is none: first from the current joints, then from random arm configurations
        (``attempts`` in all)."""
        self.checker.sync(self.data.qpos)
        why = "no IK solution"
        for k in range(attempts):
            start = self.data.qpos.copy()
            if k > 0:
                b = self.ik.bounds
                start[self.ik.qadr] = self.rng.uniform(b[:, 0], b[:, 1])
            res = self.ik.solve(target, start, rng=self.rng, restarts=2)
            if not res.converged:
                why = (
                    f"IK did not converge: {res.position_error * 1000:.1f} mm, "
                    f"{np.rad2deg(res.orientation_error):.2f} deg after {res.iterations} iterations"
                )
                continue
            if self.checker.is_valid(res.q):
                line = None if then is None else self._approach_blocked(res.qpos, target, then)
                if line is None:
                    return res.q
                why = f"from every IK solution found, the approach is blocked: {line}"
                continue
            pairs = self.checker.colliding_pairs(res.q)
            why = "every IK solution found is in collision: " + ", ".join(
                f"{a} vs {b}" for a, b in pairs[:3]
            )
        return why

    def _approach_blocked(
        self, qpos: NDArray[np.float64], target: Pose, then: Approach
    ) -> str | None:
        d = np.asarray(then.direction, dtype=float)
        if then.frame == "tool":
            d = target.rotation @ d
        elif then.frame == "base":
            d = self.base_pose().rotation @ d
        return approach.blocked(
            self.ik_cart, self.checker, qpos, target, d / np.linalg.norm(d), then.distance
        )

    def move_joints(self, goal: NDArray[np.float64], *, timeout_s: float = 5.0) -> MotionResult:
        """Planned, collision-free motion of the arm joints to ``goal`` (k,) [rad]."""
        self.checker.sync(self.data.qpos)
        start = self.arm.q(self.data)
        plan = self.planner.plan(start, goal, timeout_s=min(self.plan_timeout_s, timeout_s))
        if not plan.ok:
            return MotionResult(
                MotionStatus.NO_PATH, plan.detail, plan.planning_time_s, collision=plan.collision
            )
        traj = time_parameterize(plan.path, self.arm.vmax, speed=self.speed)
        res = track(self.model, self.data, self.arm, traj, self.step, timeout_s=timeout_s)
        if res.ok:
            return MotionResult(MotionStatus.SUCCEEDED, "", plan.planning_time_s, res.max_error)
        status = (
            MotionStatus.TIMEOUT if res.end is TrackEnd.TIMEOUT else MotionStatus.TRACKING_ERROR
        )
        return MotionResult(status, res.detail, plan.planning_time_s, res.max_error)

    def move_arm_posture(self, posture: ArmPosture, *, timeout_s: float = 5.0) -> MotionResult:
        """Torso and head to the posture first (their servos), then the planned arm motion."""
        p = self.handle.profile
        values = p.posture(posture)
        for j, act in zip(p.extra_joints, self.handle.extra_ctrl, strict=True):
            self.data.ctrl[act] = values.get(j, self.data.ctrl[act])
        self._settle_extras(2.0)
        return self.move_joints(np.asarray(p.arm_posture(posture)), timeout_s=timeout_s)

    def _settle_extras(self, timeout_s: float) -> None:
        h = self.handle
        t0 = self.data.time
        while len(h.extra_qpos) and self.data.time - t0 < timeout_s:
            err = np.abs(self.data.qpos[h.extra_qpos] - self.data.ctrl[h.extra_ctrl])
            if np.max(err) < 2e-3:
                return
            self.step()

    def cartesian_move(
        self,
        direction: tuple[float, float, float],
        *,
        frame: Frame = "world",
        speed: float = 0.05,
        max_distance: float = 0.1,
        stop_force: float | None = None,
        stop_speed: float | None = None,
        timeout_s: float = 5.0,
    ) -> CartesianResult:
        d = self._world_direction(direction, frame)
        lim = CartesianLimits(max_distance, stop_force, stop_speed, timeout_s)
        return cartesian_move(
            self.model, self.data, self.arm, self.ik_cart, self.sensor, self.step, d, speed, lim
        )

    def press(
        self,
        direction: tuple[float, float, float],
        force: float,
        *,
        frame: Frame = "world",
        speed: float = 0.03,
        max_distance: float = 0.1,
        timeout_s: float = 5.0,
    ) -> CartesianResult:
        """TFF force mode: move along ``direction`` until pressing with ``force`` [N] (held for
        0.2 s: stop ``contact``), at most ``speed`` [m/s] and ``max_distance`` [m]."""
        lim = CartesianLimits(max_distance, None, None, timeout_s, press_force=force)
        d = self._world_direction(direction, frame)
        return cartesian_move(
            self.model, self.data, self.arm, self.ik_cart, self.sensor, self.step, d, speed, lim
        )

    def _world_direction(self, direction: tuple[float, float, float], frame: Frame) -> NDArray:
        d = np.asarray(direction, dtype=float)
        if frame == "tool":
            return self.tool_pose().rotation @ d
        if frame == "base":
            return self.base_pose().rotation @ d
        return d

    # gripper -------------------------------------------------------------------------------
    def open_gripper(self, width: float | None = None, *, timeout_s: float = 3.0) -> GripperState:
        f = self.handle.profile.gripper.max_force
        return gripper.open_gripper(
            self.model, self.data, self.grip, self.step, width, timeout_s, max_force=f
        )

    def close_gripper(self, force: float, *, timeout_s: float = 3.0) -> GripperState:
        spec = self.handle.profile.gripper
        f = float(np.clip(force, spec.min_force, spec.max_force))
        return gripper.close_gripper(self.model, self.data, self.grip, self.step, f, timeout_s)

    # base ----------------------------------------------------------------------------------
    def navigate(
        self, goal: Pose, *, timeout_s: float = 60.0, until: Callable[[], bool] | None = None
    ) -> NavigationResult:
        result = navigation.navigate(
            self.scene, self.robot_id, goal, timeout_s=timeout_s, on_step=self.on_step, until=until
        )
        self.park()
        return result

    def idle(self, duration_s: float) -> None:
        for _ in range(max(1, round(duration_s / self.model.opt.timestep))):
            self.step()

    # attached object -----------------------------------------------------------------------
    def attach(self, object_id: str, grasp: Pose, size: tuple[float, float, float]) -> None:
        self.attached = (object_id, grasp, size)
        if object_id in self.scene.object_bodies:
            self.checker.attach(object_id, object_id, grasp)
        else:
            log.warning(
                "attach: object %r has no body in the scene; not collision checked", object_id
            )

    def detach(self) -> None:
        self.attached = None
        self.checker.detach()
