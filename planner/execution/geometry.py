"""The one feasibility check of ``plan``, ``run``, the API and the console, from the robot models.

:func:`check_for` gives the :class:`~planner.execution.feasibility.Feasibility` every plan of a
session is made after: the plan that ``skillplan plan`` shows, the console's ``/api/plan``, and
every plan of a run (sim or symbolic backend) go through the same check with the same cache, so
the plan shown is the run's first plan.

With ``geometry`` (the default) and robots that have simulation models, the check asks a
:class:`SceneModel`: the scenario's MuJoCo scene (robots.sim), built once per world layout, on
which the sim backend's own probes run kinematically (``mj_kinematics`` and IK on the model, never
``mj_step``): the arm's IK for every grasp and place spot from the docked base, and whether a
camera can be turned to see an object. Before each check the scene's objects and robot bases
are put where the world model has them. Without ``geometry`` (``plan --no-geometry``, pure
symbolic studies) the check uses the robot models' numbers only: payload, gripper opening and
reach shell.

Scenes are shared by every session on the same layout, verdicts by every session on the same
world state (each a small LRU), so opening a scenario again costs no second build.
"""

from __future__ import annotations

import json
import logging
import threading
from collections import OrderedDict
from collections.abc import Callable, Collection, Mapping, Sequence
from typing import TypeVar

from domain.store.serialize import world_to_dict
from domain.world.entities import InGripper
from domain.world.model import World
from domain.world.pose import Pose
from planner.execution.feasibility import Feasibility, Verdicts
from skills.faults import FaultPlan
from skills.profile import RobotProfile

log = logging.getLogger(__name__)
KEEP = 4  # scenes (and verdict caches) kept for reuse, least recently used dropped

T = TypeVar("T")


class SceneModel:
    """The robots' MuJoCo scene of a world layout, probed kinematically.

    ``reach_ik`` and ``sight`` are the sim backend's own checks (robots.sim.backend) on a
    scene that is never stepped; ``sync`` moves the scene's free objects and robot bases to a
    world model's poses (forward kinematics only)."""

    def __init__(self, world: World, profiles: Mapping[str, RobotProfile]) -> None:
        from planner.execution.backends import BackendOptions
        from robots.sim.backend import SimBackend  # here: symbolic use needs no MuJoCo

        opts = BackendOptions(FaultPlan(), 0, None, None, "geometric")  # no renderer needed
        self._probe = SimBackend(world.copy(), profiles, opts)
        self.lock = threading.RLock()

    def sync(self, world: World) -> None:
        """Put the scene's objects resting on a surface and the robots' bases where ``world``
        has them (what a gripper holds stays with the gripper)."""
        import mujoco

        scene = self._probe.scene
        m, d = scene.model, scene.data
        for oid, body in scene.object_bodies.items():
            obj = world.objects.get(oid)
            if obj is None or isinstance(obj.location, InGripper):
                continue
            pose = world.object_pose(oid)
            adr = m.jnt_qposadr[m.body_jntadr[body]]
            d.qpos[adr : adr + 7] = [*pose.position, *pose.quat]
        for rid, h in scene.robots.items():
            if rid in world.robots:
                p = world.robots[rid].pose
                d.qpos[h.base_qpos] = (p.position[0], p.position[1], p.yaw)
        mujoco.mj_kinematics(m, d)

    def reach_ik(
        self, robot_id: str, base: Pose, targets: Sequence[Pose], touching: Collection[str] = ()
    ) -> bool:
        """See ``SimBackend.reach_ik``: the arm's IK for every target from ``base``."""
        return self._probe.reach_ik(robot_id, base, targets, touching)

    def sight(self, robot_id: str, base: Pose, target: Pose) -> bool:
        """See ``SimBackend.sight``: a camera can be turned to see ``target`` from ``base``."""
        return self._probe.sight(robot_id, base, target)

    @property
    def sim_time(self) -> float:
        """The scene's simulated time [s]: 0, the check never steps the physics."""
        return float(self._probe.scene.data.time)


_SCENES: OrderedDict[str, SceneModel] = OrderedDict()
_VERDICTS: OrderedDict[str, Verdicts] = OrderedDict()
_LOCK = threading.Lock()


def check_for(
    world: World, profiles: Mapping[str, RobotProfile], *, geometry: bool = True
) -> Feasibility:
    """The feasibility check for plans from ``world``: with the scene's IK and sight probes when
    ``geometry`` and every robot has a simulation model, else the robot models' numbers only."""
    if not geometry or not has_sim_models(world):
        return Feasibility(
            profiles, cache=_cached(_VERDICTS, "numbers:" + state_key(world), Verdicts)
        )
    layout = layout_key(world)
    try:
        scene = _cached(_SCENES, layout, lambda: SceneModel(world, profiles))
    except ModuleNotFoundError as e:  # no MuJoCo here: the models' numbers only
        log.warning("no geometric check (%s): payload, gripper and reach shell only", e)
        return check_for(world, profiles, geometry=False)
    verdicts = _cached(_VERDICTS, "scene:" + state_key(world), lambda: Verdicts(scene.lock))
    return Feasibility(profiles, scene.reach_ik, scene.sight, sync=scene.sync, cache=verdicts)


def has_sim_models(world: World) -> bool:
    """Whether every robot of ``world`` is of a model with a simulation (MJCF) model."""
    from robots.profiles import PROFILES

    return bool(world.robots) and all(r.model in PROFILES for r in world.robots.values())


def layout_key(world: World) -> str:
    """What the scene is built from: floor, stations, surfaces, obstacles, the robots' ids and
    models, the objects' ids and sizes and what is held (not where robots and objects are)."""
    data = world_to_dict(world)
    for r in data.get("robots", []):
        for k in ("pose", "station", "tool"):
            r.pop(k, None)
    for o in data.get("objects", []):
        held = o.pop("location", {}).get("held_by")  # built into the scene in its gripper
        if held is not None:
            o["held_by"] = held
    return json.dumps(data, sort_keys=True, default=str)


def state_key(world: World) -> str:
    """The whole world model (layout and where everything is), as a cache key."""
    return json.dumps(world_to_dict(world), sort_keys=True, default=str)


def _cached(store: OrderedDict[str, T], key: str, make: Callable[[], T]) -> T:
    with _LOCK:
        if key in store:
            store.move_to_end(key)
            return store[key]
    value = make()
    with _LOCK:
        store[key] = value
        while len(store) > KEEP:
            store.popitem(last=False)
    return value
