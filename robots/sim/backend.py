"""The ``sim`` execution backend: MuJoCo physics and the real primitives.

The scene is built once from the initial world (the ground truth lives in the physics from then
on). Perception updates the robot's world model only from its own sensing: localisation for the
base, joint encoders for the tool, the gripper state, and the camera's detections.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import mujoco

from domain.entities import InGripper
from domain.world import World
from robots.sim.primitives import SimPrimitives
from robots.sim.scene import build_scene
from robots.sim.video import Recorder
from skills.context import Phase, SkillContext
from skills.faults import FaultPlan
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome

if TYPE_CHECKING:
    from skills.skill import Skill

log = logging.getLogger(__name__)

AT_STATION = (0.05, 0.09)  # [m, rad] within which a base counts as standing at a station


class SimBackend:
    name = "sim"

    def __init__(self, truth: World, profiles: Mapping[str, RobotProfile], opts: Any) -> None:
        self.profiles = profiles
        self.faults: FaultPlan = opts.faults
        self.scene = build_scene(truth, seed=opts.seed)
        run_dir = opts.run_dir
        self.recorder = Recorder(self.scene, opts.video, run_dir / "keyframes" if run_dir else None)
        self.prims = {
            rid: SimPrimitives(self.scene, rid, seed=opts.seed + k, on_step=self._on_step)
            for k, rid in enumerate(sorted(truth.robots))
        }
        self.step = 0
        self.events: list[str] = []

    def _on_step(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.recorder.on_step(model, data)

    def primitives(self, robot_id: str) -> SimPrimitives:
        return self.prims[robot_id]

    def sim_time(self) -> float:
        return float(self.scene.data.time)

    def drain_events(self) -> list[str]:
        events, self.events = self.events, []
        return events

    def close(self) -> None:
        self.recorder.close()

    # perception -------------------------------------------------------------------------------
    def perceive(self, ctx: SkillContext, call: SkillCall, phase: Phase) -> None:
        prims, world = self.prims[ctx.robot], ctx.world
        base = prims.base_pose()
        world.move_robot(ctx.robot, base, self._station_at(world, ctx.profile, base))
        world.set_tool(ctx.robot, prims.tool_pose())
        holding = prims.gripper_state().holding
        held = world.held_by(ctx.robot)
        for d in prims.detect(None):
            if d.object_id not in world.objects or d.surface is None:
                continue
            if held is not None and d.object_id == held.id and holding:
                continue  # seen in the gripper
            world.put_on(d.object_id, d.surface, world.surface_pose(d.surface).inverse() @ d.pose)
        if (
            held is not None
            and not holding
            and isinstance(world.object(held.id).location, InGripper)
        ):
            log.warning("%s: gripper is empty but %s was not seen anywhere", ctx.robot, held.id)

    def _station_at(self, world: World, profile: RobotProfile, base: Any) -> str | None:
        for station in world.stations.values():
            dock = profile.model.base_at(station.pose)
            if dock.distance(base) <= AT_STATION[0] and dock.angle_to(base) <= AT_STATION[1]:
                return station.id
        return None

    # execution --------------------------------------------------------------------------------
    def execute(self, skill: Skill, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        self.step += 1
        self.recorder.focus = ctx.robot
        self.prims[ctx.robot].park()
        outcome = skill.execute(ctx, call)
        if self.recorder.active:
            self.recorder.keyframe(f"{self.step:02d}_{call.skill}")
        return outcome
