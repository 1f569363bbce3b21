"""Base navigation in the simulation: plan the legs on the floor map, then drive them, as a state
machine that advances one control period per :meth:`Navigation.step`.

The legs come from the one leg planner (:func:`robots.sim.base.legs.plan`) on the map of the
scene: round the other robots where they stand and where those that are driving are going (their
goals' footprints; without such a way, round where they stand only). The driver
(:mod:`robots.sim.base.drive`) follows them with pure pursuit. A differential base (Little
Helper) is only ever commanded a forward speed along its heading and a yaw rate: it turns in place
where needed and never moves sideways. A holonomic base (PR2) also corrects its cross-track error
sideways within its sideways cap and settles on the goal with a full planar P controller.

The phases and their transitions are data (:mod:`robots.sim.base.phases`):

- WAIT_FOR_WAY: no route and another robot on the move (leaving the station this one drives to,
  say): stand, plan again every second, at most ``wait_s``; NO_PATH at once when none moves.
- DRIVE: follow the legs. Another robot seen in the way ahead, or driving so that it will be
  there when this one is (its velocity held; robots give way by id, :func:`obstacles.crossing`,
  but not where they stand next to the other's goal: stopping there would keep it from it): brake, then WAIT (at
  most ``waits`` times), else REROUTE. But where waiting would stand in the way ahead of the
  robot it gives way to (announced by its navigation, :func:`obstacles.going_along`: it comes
  head on, say), a route that keeps out of that way (``BEYOND_M`` past this robot, costing at
  most ``SIDESTEP_S`` more by the route estimate) is driven on the move instead (SHORTCUT, at
  most ``sidesteps`` times), that robot's crossings not given way to on it. Once the others
  have moved (``MOVED_M``), plan again from here and, when that way is much shorter than what
  is left (``SHORTER_M``, ``SHORTER``) or sooner by the route estimate (``SOONER_S``: its stops
  and turns in place count), SHORTCUT to it (at most ``shortcuts`` times): a route round a
  robot that stood in the way and has left since is a detour.
- WAIT: stand while the robot is in the way ahead (at most ``wait_s``); the way ahead
  (``clear_ahead``) free again: DRIVE on along the same route; the robot stood still
  (``still_s``) or the wait ran out: REROUTE. Of two robots waiting for each other, the one
  with the greater id waits on (``obstacles.yields_to``) while the other drives round it,
  unless it stands next to where the other is going (``obstacles.beside_goal``): it drives round.
- REROUTE: plan round the robot where it stands (at most ``reroutes`` times), then DRIVE;
  no way round it while other robots move: WAIT_FOR_WAY (once per navigation), still waiting
  for that robot (which, waiting for this one too, waits on: ``obstacles.yields_to``; unless
  it is what leaves no way, ``scene_legs.free_but_for``: then it may drive round).
- SETTLE: the fine alignment on the goal; a differential base that settled beside it backs up
  along the goal heading (where that is free) and approaches again (``retries``).
- DONE: ARRIVED (within ``pos_tol`` and ``yaw_tol``, else TIMEOUT). FAILED: NO_PATH, BLOCKED
  (something not on the map is in the way, the base touches something, or it stops making
  progress), TIMEOUT or STOPPED (the caller's ``until``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from domain.world.pose import Pose
from robots.sim.base.machine import Navigation, StepHook
from robots.sim.base.obstacles import heading_for
from robots.sim.base.phases import NavStep, Phase
from robots.sim.base.scene_legs import NavConfig, floor_pose, plan_legs, sweep_radius
from robots.sim.world.scene import Scene
from skills.primitives import NavigationResult, NavStatus

__all__ = ["NavConfig", "NavStep", "Navigation", "Phase", "navigate", "plan_legs", "sweep_radius"]


def navigate(
    scene: Scene,
    robot_id: str,
    goal: Pose,
    *,
    timeout_s: float = 60.0,
    on_step: StepHook | None = None,
    config: NavConfig | None = None,
    until: Callable[[], bool] | None = None,
) -> NavigationResult:
    """Drive ``robot_id``'s base to the floor pose ``goal`` (world), stepping the physics: a
    :class:`Navigation` stepped to its result (while it runs, the others plan round its goal).

    timeout_s: simulated time budget [s]; on_step: called after every physics step (video);
    until: checked every control period, the base brakes and stops (STOPPED) once it is true.
    """
    cfg = config or NavConfig()
    goal = floor_pose(goal)
    done = _already_there(scene, robot_id, goal, cfg)
    if done is not None:
        return done
    with heading_for(scene, robot_id, goal):  # the others plan round where it is going
        return Navigation(scene, robot_id, goal, cfg, timeout_s, on_step, until).run()


def _already_there(
    scene: Scene, robot_id: str, goal: Pose, cfg: NavConfig
) -> NavigationResult | None:
    """ARRIVED "already there" when the base is on ``goal`` within the tolerances, else None."""
    here = scene.base_pose(robot_id)
    pos_err = math.dist(here.position[:2], goal.position[:2])
    yaw_err = abs(math.remainder(here.yaw - goal.yaw, 2 * math.pi))
    if pos_err <= cfg.pos_tol and yaw_err <= cfg.yaw_tol:
        return NavigationResult(NavStatus.ARRIVED, pos_err, yaw_err, "already there")
    return None
