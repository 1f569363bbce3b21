"""The ``sim`` execution backend: MuJoCo physics and the real primitives.

The scene is built once from the initial world (the ground truth lives in the physics from then
on). Perception updates the robot's world model only from its own sensing: localisation for the
base, joint encoders for the tool, the gripper state, and the camera's detections.
"""

from __future__ import annotations

import logging
import random
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError
from domain.world.entities import InGripper, OnSurface
from domain.world.model import World
from domain.world.pose import Pose
from robots.sim.arm import approach
from robots.sim.arm.ik import IKSolver
from robots.sim.disturbances import AFTER, BEFORE, apply
from robots.sim.primitives import SimPrimitives
from robots.sim.sensing.video import Recorder
from robots.sim.world import checkpoint
from robots.sim.world.scene import build_scene
from skills.context import Executable, Phase, SkillContext
from skills.faults import SIM_FAULTS, Change, Disturbance, Fault, FaultJournal, FaultPlan
from skills.primitives import doubted
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome

log = logging.getLogger(__name__)

AT_STATION = (0.05, 0.09)  # [m, rad] within which a base counts as standing at a station
HELD_NEAR = 0.08  # [m] a detected object this close to a closed gripper's tool is in it
REACH_IK_ITERS = 80  # iterations per start of the IK reach check before planning
REACH_TRIES = 6  # starts of the reach check's first target (the pick's own IK tries 6 too)


class SimBackend:
    name = "sim"
    # a checkpoint of the truth: the physics (robots.sim.world.checkpoint)
    checkpoint_suffix = ".npz"

    def __init__(self, truth: World, profiles: Mapping[str, RobotProfile], opts: Any) -> None:
        self.profiles = profiles
        self.faults: FaultPlan = opts.faults
        unsupported = sorted({f.kind for f in self.faults.faults} - set(SIM_FAULTS))
        if unsupported:
            raise BadInputError(
                f"fault {', '.join(unsupported)} is not available with --backend sim "
                f"(sim injects {', '.join(SIM_FAULTS)}); use --backend symbolic"
            )
        self.layout = truth  # surfaces and object sizes; the state lives in the physics
        self.rng = random.Random(opts.seed)
        self._unseen: set[str] = set()
        self.scene = build_scene(truth, seed=opts.seed)
        run_dir = opts.run_dir
        self.recorder = Recorder(self.scene, opts.video, run_dir / "keyframes" if run_dir else None)
        self.prims = {
            rid: SimPrimitives(
                self.scene,
                rid,
                seed=opts.seed + k,
                on_step=self._on_step,
                perception=opts.perception,
            )
            for k, rid in enumerate(sorted(truth.robots))
        }
        for obj in truth.objects.values():  # a resumed run: what the belief has in a gripper
            if isinstance(obj.location, InGripper):
                self.prims[obj.location.robot].attach(obj.id, obj.location.grasp, obj.size)
        self.step = 0  # the run's steps started so far (as KIND@STEP counts them)
        self.events: list[str] = []
        self.journal: FaultJournal = self._keep  # where a fault goes before it applies
        self.keyframes_due: list[str] = []
        self._started: dict[str, int] = {}  # robot -> the run's number of the step it runs
        self._origin: dict[str, OnSurface] = {}  # where held objects were last known to rest
        self._reach_solvers: dict[str, IKSolver] = {}
        self._handled: dict[str, str] = {}  # robot -> the object of its last pick or place

    def reach_ik(
        self, robot_id: str, base: Pose, targets: Sequence[Pose], touching: Collection[str] = ()
    ) -> bool:
        """Whether the robot's arm reaches every tool target (world) by IK with its base at
        ``base``, arm from its home posture, the first target (a pregrasp or a place pose)
        collision-free except with the objects ``touching`` (those beside a place spot; a
        pick's pregrasp must clear the object to grasp as the pick's own motion does, so a pick
        passes none; at the later targets the fingers touch them), the straight motion from
        each target to the next with the arm's links clear (the check the pick's and the
        place's own approach makes: :mod:`robots.sim.arm.approach`), with the gripper empty
        (what it holds now it will have put down). A kinematic check: the simulation is not
        touched. The cheap check before planning
        (planner.execution.feasibility)."""
        prims = self.prims[robot_id]
        if robot_id not in self._reach_solvers:
            site, joints = prims.ik.site, prims.ik.joints
            self._reach_solvers[robot_id] = IKSolver(self.scene.model, site, joints, solver="daqp")
        solver, h = self._reach_solvers[robot_id], prims.handle
        q0 = self.scene.data.qpos.copy()
        q0[h.base_qpos] = (base.position[0], base.position[1], base.yaw)
        q0[h.arm_qpos] = h.profile.arm_posture("home")
        rng = np.random.default_rng(0)
        held = prims.checker.attached  # what it holds now it will have put down by then
        prims.checker.detach()
        prims.checker.sync(q0)  # the scene as it is, this robot docked at ``base``
        if held is not None:  # nor is it in the way where it hangs in the gripper now
            touching = {*touching, held.object_id}
        try:
            q = self._first_reach(solver, prims, robot_id, q0, targets, touching, rng)
            if q is None:
                return False
            for target in targets[1:]:
                res = solver.solve(target, q, max_iters=REACH_IK_ITERS, restarts=1, rng=rng)
                if not res.converged:
                    return False
                q = res.qpos
            return True
        finally:
            prims.checker.sync(self.scene.data.qpos)
            if held is not None:
                prims.checker.attach(held.object_id, held.object_id, held.grasp)

    def sight(self, robot_id: str, base: Pose, target: Pose) -> bool:
        """Whether the robot, its base at ``base``, can turn its camera to see ``target``'s
        position (frustum only: what occludes it now may have moved by then). The check before
        planning (planner.execution.feasibility); see SimPrimitives.could_see."""
        return self.prims[robot_id].could_see(base, target)

    # truth -------------------------------------------------------------------------------------
    def checkpoint(self, path: Path) -> None:
        """Save the physics (the truth) to ``path``."""
        checkpoint.save(self.scene.model, self.scene.data, path)

    def restore(self, path: Path) -> None:
        """Put the physics back as saved at ``path``; the primitives hold the restored base
        poses and the gripper commands restored."""
        checkpoint.restore(self.scene.model, self.scene.data, path)
        for prims in self.prims.values():
            prims.park()

    def _first_reach(
        self,
        solver: IKSolver,
        prims: SimPrimitives,
        robot_id: str,
        q0: NDArray[np.float64],
        targets: Sequence[Pose],
        touching: Collection[str],
        rng: np.random.Generator,
    ) -> NDArray[np.float64] | None:
        """A solution (nq,) for the first target, collision-free but for ``touching``, from
        which the straight motion to the second target is clear; tried from ``q0`` and then
        from random arm configurations, as the pick's and the place's own IK does
        (``SimPrimitives.move_arm`` with an approach); None when there is none."""
        first = targets[0]
        for attempt in range(REACH_TRIES):
            start = q0.copy()
            if attempt:
                b = prims.ik.bounds
                start[prims.ik.qadr] = rng.uniform(b[:, 0], b[:, 1])
            res = solver.solve(first, start, max_iters=REACH_IK_ITERS, restarts=1, rng=rng)
            if not res.converged and attempt == 0:  # before saying "no IK", try harder
                res = solver.solve(first, start, max_iters=150, restarts=4, rng=rng)
            if not res.converged:
                continue
            hits = prims.checker.colliding_pairs(res.q)
            if any(not self._ignorable(pair, robot_id, touching) for pair in hits):
                continue
            if len(targets) > 1 and self._approach_blocked(
                solver, prims, res.qpos, first, targets[1], robot_id, touching
            ):
                continue
            return np.asarray(res.qpos, dtype=float)
        return None

    def _approach_blocked(
        self,
        solver: IKSolver,
        prims: SimPrimitives,
        qpos: NDArray[np.float64],
        a: Pose,
        b: Pose,
        robot_id: str,
        touching: Collection[str],
    ) -> bool:
        """Whether the straight motion of the tool from ``a`` (at ``qpos``) to ``b`` hits
        something with the arm's links (what :meth:`_ignorable` says aside)."""
        line = b.t - a.t
        distance = float(np.linalg.norm(line))
        if distance < 1e-6:
            return False
        why = approach.blocked(
            solver,
            prims.checker,
            qpos,
            a,
            line / distance,
            distance,
            lambda pair: self._ignorable(pair, robot_id, touching),
        )
        return why is not None

    def reapply(self, d: Disturbance) -> None:
        """Make a lasting disturbance's change in the physics again (a resume: it fired after
        the physics restored was saved); one of the step in flight is gone with it and is
        left."""
        if d.lasting:
            apply(self.layout, self.prims.get(d.robot) or next(iter(self.prims.values())), d)

    def _ignorable(self, pair: Sequence[str], robot_id: str, touching: Collection[str]) -> bool:
        """A contact the reach check does not count: with an object the fingers may touch, or
        with another robot (it will have moved: a robot docks at a free station only)."""
        others = tuple(f"{r}/" for r in self.prims if r != robot_id)
        return any(n in touching or (others and n.startswith(others)) for n in pair)

    def _on_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.recorder.on_step(model, data)

    def primitives(self, robot_id: str) -> SimPrimitives:
        return self.prims[robot_id]

    def sim_time(self) -> float:
        return float(self.scene.data.time)

    def drain_events(self) -> list[str]:
        events, self.events = self.events, []
        return events

    def _keep(self, d: Disturbance) -> None:
        """The journal of a backend no run has given one: kept for :meth:`drain_events`."""
        self.events.append(f"{d.kind}: {d.what}")

    def drain_detections(self) -> list[dict[str, Any]]:
        """The image detections' estimates since the last call (for the trace), by robot."""
        out: list[dict[str, Any]] = []
        for rid, prims in sorted(self.prims.items()):
            if prims.eyes is not None:
                out += [{"robot": rid, **e.to_json()} for e in prims.eyes.drain()]
        return out

    def close(self) -> None:
        self.recorder.close()

    # perception -------------------------------------------------------------------------------
    def perceive(self, ctx: SkillContext, call: SkillCall, phase: Phase) -> None:
        if phase == "pre":
            self.step += 1
            self._started[ctx.robot] = self.step
            for fault in self.faults.due(self.step, call.skill):
                self._inject(fault, ctx, call, BEFORE)
        prims, world = self.prims[ctx.robot], ctx.world
        base = prims.base_pose()
        world.move_robot(ctx.robot, base, self._station_at(world, ctx.profile, base))
        world.set_tool(ctx.robot, prims.tool_pose())
        holding = prims.gripper_state().holding
        seen = set()
        for d in prims.detect(None):
            if d.object_id not in world.objects or d.object_id in self._unseen:
                continue
            if self._held_by_someone(world, d.object_id, d.pose):
                continue  # seen in a gripper: held, not on a surface
            if d.surface is not None:
                seen.add(d.object_id)
                if not doubted(world, d):  # in part, away from the belief: kept (the pick looks)
                    pose = world.surface_pose(d.surface).inverse() @ d.pose
                    world.put_on(d.object_id, d.surface, pose)
            elif self._where_believed(world, d.object_id, d.pose):
                seen.add(d.object_id)  # seen there, not fitted (partly hidden): not missing
        self._unseen.clear()
        if holding and world.held_by(ctx.robot) is None:
            self._adopt(world, ctx.robot)
        for obj in list(world.objects.values()):
            loc = obj.location
            lost_hold = isinstance(loc, InGripper) and loc.robot == ctx.robot and not holding
            if obj.id in seen or not (lost_hold or isinstance(loc, OnSurface)):
                continue
            if lost_hold or prims.in_plain_view(world.object_pose(obj.id), obj.size):
                self._lose(world, obj.id)

    @staticmethod
    def _where_believed(world: World, obj_id: str, pose: Pose) -> bool:
        """Whether a detection with no surface (its box not fitted: partly hidden, its points'
        centroid as position) lies within the object's diagonal of where the belief has it on
        a surface: the object is there, its belief stays."""
        obj = world.object(obj_id)
        if not isinstance(obj.location, OnSurface):
            return False
        return world.object_pose(obj_id).distance(pose) <= float(np.linalg.norm(obj.size))

    def _held_by_someone(self, world: World, obj_id: str, pose: Pose) -> bool:
        """Whether a robot's closed gripper has the detected object between its fingers; the
        belief is made to say so (an object is never both held and on a surface)."""
        for rid, prims in self.prims.items():
            if prims.gripper_state().holding and prims.tool_pose().distance(pose) < HELD_NEAR:
                held = world.held_by(rid)
                if held is None:
                    world.grasp(obj_id, rid, prims.tool_pose().inverse() @ pose)
                if held is None or held.id == obj_id:
                    return True
        return False

    def _adopt(self, world: World, robot_id: str) -> None:
        """The gripper holds something the belief has nowhere in it: the object this robot
        handled last (the camera does not see between the fingers)."""
        last = self._handled.get(robot_id)
        if last is None or last not in world.objects:
            return
        loc = world.object(last).location
        if isinstance(loc, InGripper) and loc.robot != robot_id:
            return
        tool = self.prims[robot_id].tool_pose()
        world.grasp(last, robot_id, tool.inverse() @ world.object_pose(last))

    def _lose(self, world: World, obj_id: str) -> None:
        """Not where the model had it: missing (from where it was last known to rest)."""
        loc = world.object(obj_id).location
        if isinstance(loc, InGripper):
            origin = self._origin.get(obj_id)
            if origin is None:
                return
            world.put_on(obj_id, origin.surface, origin.local)
        world.mark_missing(obj_id)

    def _station_at(self, world: World, profile: RobotProfile, base: Any) -> str | None:
        for station in world.stations.values():
            dock = profile.model.base_at(station.pose)
            if dock.distance(base) <= AT_STATION[0] and dock.angle_to(base) <= AT_STATION[1]:
                return station.id
        return None

    # execution --------------------------------------------------------------------------------
    def execute(self, skill: Executable, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        self.recorder.focus = ctx.robot if self.scene.lockstep is None else None  # all: the floor
        self.prims[ctx.robot].park()
        loc = (
            ctx.world.object(call.binding["object"]).location if "object" in call.binding else None
        )
        if isinstance(loc, OnSurface):
            self._origin[call.binding["object"]] = loc
        if "object" in call.binding:
            self._handled[ctx.robot] = str(call.binding["object"])
        outcome = skill.execute(ctx, call)
        if call.skill == "place" and not self.prims[ctx.robot].gripper_state().holding:
            self._origin[call.binding["object"]] = _released_at(ctx.world, call)
        if outcome.ok:
            for fault in self.faults.due(self.step, call.skill):
                self._inject(fault, ctx, call, AFTER)
        name = keyframe_name(self._started.get(ctx.robot, self.step), ctx.robot, call.skill)
        if self.recorder.active and self.scene.lockstep is None:
            self.recorder.keyframe(name)
        elif self.recorder.active:  # rendered by the stepping thread (robots.sim.concurrent)
            self.keyframes_due.append(name)
        return outcome

    def _inject(
        self, fault: Fault, ctx: SkillContext, call: SkillCall, table: Mapping[str, Any]
    ) -> None:
        """Decide the fault's change, write it to the journal, then make it."""
        b, prims = call.binding, self.prims[ctx.robot]
        change: Change | None
        if fault.kind == "detection_miss" and table is BEFORE:
            change = Change(b["object"], None, f"{b['object']} is not seen this time")
        elif fault.kind in table:
            change = table[fault.kind](self.layout, prims, self.rng, b)
        else:
            return
        if change is None:
            return
        fault.fired = True
        index = self.faults.index(fault)
        d = Disturbance(fault.kind, index, self.step, ctx.robot, call.skill, *change)
        self.journal(d)
        log.info("fault %s", change.what)
        if fault.kind == "detection_miss":
            self._unseen.add(b["object"])
        else:
            apply(self.layout, prims, d)


def keyframe_name(step: int, robot: str, skill: str) -> str:
    """A keyframe's file name (no suffix): the run's step number (steps numbered as they start,
    as ``--fault`` numbers them), the robot and the skill, e.g. ``03_pr2_pick``: unique in a
    run, robots working at once included."""
    return f"{step:02d}_{robot}_{skill}"


def _released_at(world: World, call: SkillCall) -> OnSurface:
    """Where a place let go of its object: the place spot (the object was last known there)."""
    b = call.binding
    size = world.object(b["object"]).size
    return OnSurface(
        b["surface"], Pose.from_xyz_yaw(float(b["x"]), float(b["y"]), size[2] / 2, 0.0)
    )
