"""World -> MuJoCo scene: ``build_scene(world, seed=...)`` and the :class:`Scene` it returns.

The scene holds the compiled model and data, one :class:`~robots.sim.world.handles.RobotHandle` per
robot and the body id of every object. Robots start at their world poses with the arm in the
profile's ``home`` posture and the gripper open; an object held in the world starts held in the
gripper (squeezed with the profile's grip force). Building is deterministic for a seed.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError, closest
from domain.world.entities import InGripper
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import SimProfile
from robots.sim.world import mjcf_robots, mjcf_world
from robots.sim.world.handles import RobotHandle, make_handle
from robots.sim.world.lockstep import Lockstep

log = logging.getLogger(__name__)

INITIAL_KEY = 0  # keyframe holding the initial state (``Scene.reset``)


@dataclass
class Scene:
    """A compiled simulation of a world. ``world`` is the world it was built from (a copy)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    world: World
    seed: int
    robots: dict[str, RobotHandle]
    object_bodies: dict[str, int]
    static_geoms: dict[str, int] = field(default_factory=dict)  # tables and obstacles by id
    lockstep: Lockstep | None = None  # set while several robots run skills at once

    def in_lockstep(self, robot_id: str) -> bool:
        """Whether ``robot_id``'s primitives step in lockstep (call ``lockstep.tick``)."""
        return self.lockstep is not None and self.lockstep.owns(robot_id)

    # lookup -------------------------------------------------------------------------------
    def robot(self, robot_id: str) -> RobotHandle:
        if robot_id not in self.robots:
            hint = closest(robot_id, list(self.robots))
            did = f" Did you mean {hint[0]!r}?" if hint else ""
            raise BadInputError(
                f"the scene has no robot {robot_id!r}.{did} Robots: {', '.join(self.robots)}"
            )
        return self.robots[robot_id]

    def object_body(self, object_id: str) -> int:
        if object_id not in self.object_bodies:
            raise BadInputError(
                f"the scene has no object {object_id!r}. Objects: {', '.join(self.object_bodies)}"
            )
        return self.object_bodies[object_id]

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    # stepping -----------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` steps of ``model.opt.timestep`` [s]."""
        mujoco.mj_step(self.model, self.data, nstep=n)

    def reset(self) -> None:
        """Back to the initial state (time 0)."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, INITIAL_KEY)
        mujoco.mj_forward(self.model, self.data)

    def forward(self) -> None:
        """Recompute positions, contacts and sensors without advancing time."""
        mujoco.mj_forward(self.model, self.data)

    # poses --------------------------------------------------------------------------------
    def body_pose(self, body_id: int) -> Pose:
        """World pose of a body frame, from the simulation."""
        return Pose(tuple(self.data.xpos[body_id]), tuple(self.data.xquat[body_id]))

    def object_pose(self, object_id: str) -> Pose:
        """World pose of an object's centre frame, from the simulation (ground truth)."""
        return self.body_pose(self.object_body(object_id))

    def site_pose(self, site_id: int) -> Pose:
        return Pose.from_rotation(
            self.data.site_xmat[site_id].reshape(3, 3), self.data.site_xpos[site_id]
        )

    def tool_pose(self, robot_id: str) -> Pose:
        """World pose of the robot's tool frame (midway between the fingertips)."""
        return self.site_pose(self.robot(robot_id).tool_site)

    def base_pose(self, robot_id: str) -> Pose:
        """The base frame on the floor (z = 0) from the base joints."""
        x, y, yaw = self.data.qpos[self.robot(robot_id).base_qpos]
        return Pose.from_xyz_yaw(float(x), float(y), 0.0, float(yaw))

    def arm_joints(self, robot_id: str) -> NDArray[np.float64]:
        """The arm's joint positions [rad] (encoders)."""
        return self.data.qpos[self.robot(robot_id).arm_qpos].copy()

    def set_gripper(self, robot_id: str, width: float, force: float | None = None) -> None:
        """Command the gripper gap [m] with a force limit [N] (default: the profile's max)."""
        h = self.robot(robot_id)
        spec = h.profile.gripper
        f = spec.max_force if force is None else force
        self.data.ctrl[h.gripper_ctrl] = spec.clamp_width(width)
        self.model.actuator_forcerange[h.gripper_ctrl] = [-f, f]


def apply_posture(model: mujoco.MjModel, data: mujoco.MjData, h: RobotHandle, name: str) -> None:
    posture = h.profile.posture(name)
    q = np.array([posture[j] for j in h.profile.arm_joints])
    data.qpos[h.arm_qpos] = q
    data.ctrl[h.arm_ctrl] = q
    data.ctrl[h.arm_vel_ctrl] = 0.0
    for j, adr, act in zip(h.profile.extra_joints, h.extra_qpos, h.extra_ctrl, strict=True):
        data.qpos[adr] = posture.get(j, 0.0)
        data.ctrl[act] = posture.get(j, 0.0)
    data.qvel[h.arm_dof] = 0.0


def _initial_state(scene: Scene) -> None:
    """Robots at their world poses, home posture, gripper open; stored as keyframe 0.

    (``model.qpos0`` is left alone: MuJoCo measures hinge and slide joints from it.)"""
    m, d = scene.model, scene.data
    for rid, h in scene.robots.items():
        pose = scene.world.robots[rid].pose
        d.qpos[h.base_qpos] = [pose.position[0], pose.position[1], pose.yaw]
        apply_posture(m, d, h, "home")
        spec = h.profile.gripper
        d.qpos[h.gripper_qpos] = spec.joint_from_width(spec.max_width)
        d.ctrl[h.gripper_ctrl] = spec.max_width
    mujoco.mj_forward(m, d)
    _place_held_objects(scene)
    m.key_qpos[INITIAL_KEY] = d.qpos
    m.key_ctrl[INITIAL_KEY] = d.ctrl
    mujoco.mj_forward(m, d)


def _place_held_objects(scene: Scene) -> None:
    """Objects the world says are held: at tool @ grasp, gripper closed on them."""
    for oid, obj in scene.world.objects.items():
        if not isinstance(obj.location, InGripper):
            continue
        h = scene.robot(obj.location.robot)
        pose = scene.site_pose(h.tool_site) @ obj.location.grasp
        adr = scene.model.jnt_qposadr[scene.model.body_jntadr[scene.object_bodies[oid]]]
        scene.data.qpos[adr : adr + 7] = [*pose.position, *pose.quat]
        extent = _extent_along(obj.size, obj.location.grasp, axis=1)
        spec = h.profile.gripper
        scene.data.qpos[h.gripper_qpos] = spec.joint_from_width(spec.clamp_width(extent))
        scene.set_gripper(h.robot_id, spec.min_width, h.profile.skill.grip_force)
        mujoco.mj_forward(scene.model, scene.data)


def _extent_along(size: tuple[float, float, float], grasp: Pose, axis: int) -> float:
    """Width [m] of a box of ``size`` (object frame) along the tool axis ``axis``."""
    r = grasp.rotation  # object axes in the tool frame, (3, 3)
    return float(np.sum(np.abs(r[axis, :]) * np.asarray(size)))


def _initial_object_poses(world: World) -> dict[str, Pose]:
    """Object centre poses for the spec; held objects are fixed up after compiling."""
    out: dict[str, Pose] = {}
    for oid, obj in world.objects.items():
        if isinstance(obj.location, InGripper):
            out[oid] = world.robots[obj.location.robot].pose @ Pose((0.0, 0.0, 1.0))
        else:
            out[oid] = world.object_pose(oid)
    return out


def build_spec(world: World, *, seed: int = 0) -> tuple[mujoco.MjSpec, dict[str, SimProfile]]:
    """The scene's MjSpec (not compiled) and the profile of each robot id."""
    spec = mujoco.MjSpec()
    mjcf_world.configure(spec, world.name)
    affinity = mjcf_robots.world_affinity(world)
    mjcf_world.add_floor(spec, world, affinity)
    mjcf_world.add_stations(spec, world)
    mjcf_world.add_tables(spec, world, affinity)
    mjcf_world.add_obstacles(spec, world, affinity)
    mjcf_world.add_objects(spec, world, affinity, seed, _initial_object_poses(world))
    profiles = mjcf_robots.add_robots(spec, world)
    spec.add_key(name="initial")
    return spec, profiles


def build_scene(world: World, *, seed: int = 0) -> Scene:
    """Compile ``world`` into a MuJoCo scene; deterministic for a ``seed``."""
    spec, profiles = build_spec(world, seed=seed)
    model = spec.compile()
    data = mujoco.MjData(model)
    robots = {rid: make_handle(model, rid, p) for rid, p in profiles.items()}
    bodies = {oid: model.body(oid).id for oid in world.objects}
    static = {
        n: model.geom(n).id
        for n in [
            *world.obstacles,
            *(s.id for s in world.surfaces.values() if s.carried_by is None),
        ]
    }
    scene = Scene(model, data, world.copy(), seed, robots, bodies, static)
    _initial_state(scene)
    log.info(
        "scene %r: %d bodies, %d geoms, %d robots",
        world.name,
        model.nbody,
        model.ngeom,
        len(robots),
    )
    return scene
