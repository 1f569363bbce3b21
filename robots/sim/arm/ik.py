"""Inverse kinematics of a tool site with mink, on a chosen subset of the model's joints.

The solver owns its own :class:`mink.Configuration` (and so its own MjData): solving never
touches the simulation state. The joints that may move are named by the caller (arm only, or
arm + base planar joints + torso); every other degree of freedom is held exactly by a
:class:`mink.DofFreezingTask` passed as an equality constraint. Joint position limits are
enforced by :class:`mink.ConfigurationLimit`, the step per iteration by :class:`mink.VelocityLimit`.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import mink
import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError
from domain.world.pose import Pose

log = logging.getLogger(__name__)


QPSolver = Literal["clarabel", "daqp"]
QP_SOLVERS: tuple[QPSolver, ...] = ("clarabel", "daqp")


class IKSetupError(BadInputError):
    """An IK problem names a joint, site or solver that does not exist."""


@dataclass(frozen=True)
class IKResult:
    """Outcome of one IK solve.

    qpos: full model configuration with the solution, shape (nq,).
    q: the free joints' values in the solver's joint order, shape (k,).
    position_error [m], orientation_error [rad]: residual of the tool site against the target.
    iterations: QP iterations used, over all restarts. converged: both errors under tolerance.
    """

    qpos: NDArray[np.float64]
    q: NDArray[np.float64]
    position_error: float
    orientation_error: float
    iterations: int
    converged: bool


def joint_dofs(model: mujoco.MjModel, joints: Sequence[str]) -> tuple[list[int], list[int]]:
    """The dof indices and qpos addresses of 1-dof joints (hinge / slide), in order."""
    dofs, qadr = [], []
    for name in joints:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            names = [model.joint(i).name for i in range(model.njnt)]
            raise IKSetupError(f"joint {name!r} is not in the model. Joints: {', '.join(names)}")
        if int(model.jnt_type[jid]) not in (
            int(mujoco.mjtJoint.mjJNT_HINGE),
            int(mujoco.mjtJoint.mjJNT_SLIDE),
        ):
            raise IKSetupError(f"joint {name!r} is not a hinge or slide joint")
        dofs.append(int(model.jnt_dofadr[jid]))
        qadr.append(int(model.jnt_qposadr[jid]))
    return dofs, qadr


def joint_bounds(model: mujoco.MjModel, joints: Sequence[str]) -> NDArray[np.float64]:
    """Position bounds of 1-dof joints, shape (k, 2); unlimited joints get [-pi, pi]."""
    out = np.empty((len(joints), 2))
    for i, name in enumerate(joints):
        j = model.joint(name)
        limited = bool(model.jnt_limited[j.id])
        out[i] = model.jnt_range[j.id] if limited else (-np.pi, np.pi)
    return out


def subset_configuration_limit(
    model: mujoco.MjModel, dofs: Sequence[int]
) -> mink.ConfigurationLimit:
    """A :class:`mink.ConfigurationLimit` on the given dofs only.

    Frozen dofs need no limit rows, and must not get any: a frozen joint resting a hair past its
    limit (a finger pressed against its stop) would make the QP infeasible."""
    lim = mink.ConfigurationLimit(model)
    keep = np.array([i for i in lim.indices if i in set(dofs)], dtype=int)
    lim.indices = keep
    lim.projection_matrix = np.eye(model.nv)[keep] if len(keep) else None
    lim._ball_qposadr = lim._ball_qposadr[:0]
    lim._ball_dofadr = lim._ball_dofadr[:0]
    lim._ball_max_angle = lim._ball_max_angle[:0]
    lim._ball_G, lim._ball_h = lim._ball_G[:0], lim._ball_h[:0]
    return lim


def pose_errors(pos: NDArray, mat: NDArray, target: Pose) -> tuple[float, float]:
    """Position error [m] and rotation angle [rad] of a frame (pos (3,), mat (3, 3)) to a target."""
    dp = float(np.linalg.norm(pos - target.t))
    r = target.rotation.T @ mat
    c = np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)
    return dp, float(np.arccos(c))


class IKSolver:
    """IK of ``site`` using only ``joints`` (1-dof joints of the model), everything else frozen.

    solver: QP back end ("clarabel" default, "daqp" fast). max_step: largest joint move per
    iteration [rad or m]. pos_tol [m] / ori_tol [rad]: convergence tolerances.
    orientation_cost: weight of the orientation error [1/rad] against the position error
    [1/m]; 0 solves for the position only (the orientation error is then not checked).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        joints: Sequence[str],
        *,
        solver: QPSolver = "clarabel",
        max_step: float = 0.3,
        damping: float = 1e-3,
        pos_tol: float = 5e-4,
        ori_tol: float = np.deg2rad(0.2),
        orientation_cost: float = 0.5,
    ) -> None:
        if solver not in QP_SOLVERS:
            raise IKSetupError(f"unknown QP solver {solver!r}; choose one of {QP_SOLVERS}")
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site) < 0:
            raise IKSetupError(f"site {site!r} is not in the model")
        self.model, self.site, self.joints, self.solver = model, site, tuple(joints), solver
        self.dofs, self.qadr = joint_dofs(model, joints)
        self.bounds = joint_bounds(model, joints)
        self.pos_tol, self.ori_tol, self.damping = pos_tol, ori_tol, damping
        self.config = mink.Configuration(model)
        self.task = mink.FrameTask(
            site, "site", position_cost=1.0, orientation_cost=orientation_cost
        )
        if orientation_cost <= 0:
            self.ori_tol = np.pi
        frozen = sorted(set(range(model.nv)) - set(self.dofs))
        self.constraints = [mink.DofFreezingTask(model, frozen)] if frozen else []
        self.limits = [
            subset_configuration_limit(model, self.dofs),
            mink.VelocityLimit(model, dict.fromkeys(self.joints, max_step)),
        ]
        self._sid = model.site(site).id

    # one step -------------------------------------------------------------------------------
    def set_target(self, target: Pose) -> None:
        """Set the tool target (world frame)."""
        self.task.set_target(mink.SE3.from_matrix(target.matrix))

    def step(self, dt: float = 1.0) -> NDArray[np.float64]:
        """One differential-IK QP from the current configuration; returns the tangent velocity
        (nv,) [rad/s or m/s] and integrates it over ``dt`` [s] in place."""
        with warnings.catch_warnings():
            # qpsolvers warns on every clarabel call that it converts the dense matrices to
            # sparse ones; they are small (nv <= ~60), the conversion is cheap: noise.
            warnings.filterwarnings("ignore", message="Converted matrix")
            v = mink.solve_ik(
                self.config,
                [self.task],
                dt,
                self.solver,
                damping=self.damping,
                limits=self.limits,
                constraints=self.constraints,
            )
        self.config.integrate_inplace(v, dt)
        return v

    def errors(self, target: Pose) -> tuple[float, float]:
        """Position [m] and orientation [rad] error of the site in the current configuration."""
        d = self.config.data
        return pose_errors(d.site_xpos[self._sid], d.site_xmat[self._sid].reshape(3, 3), target)

    # full solve -----------------------------------------------------------------------------
    def solve(
        self,
        target: Pose,
        qpos0: NDArray[np.float64],
        *,
        max_iters: int = 150,
        restarts: int = 4,
        rng: np.random.Generator | None = None,
    ) -> IKResult:
        """Solve for ``target`` (world) starting from ``qpos0`` (nq,), then from up to
        ``restarts`` random seeds of the free joints (within limits) if it does not converge."""
        rng = rng or np.random.default_rng(0)
        best: IKResult | None = None
        total = 0
        for attempt in range(restarts + 1):
            start = np.array(qpos0, dtype=float)
            if attempt > 0:
                start[self.qadr] = rng.uniform(self.bounds[:, 0], self.bounds[:, 1])
            res = self._descend(target, start, max_iters)
            total += res.iterations
            if best is None or _score(res) < _score(best):
                best = res
            if res.converged:
                break
        assert best is not None
        return IKResult(
            best.qpos,
            best.q,
            best.position_error,
            best.orientation_error,
            total,
            best.converged,
        )

    def _descend(self, target: Pose, start: NDArray[np.float64], max_iters: int) -> IKResult:
        self.config.update(start)
        self.set_target(target)
        ep, eo = self.errors(target)
        it = 0
        while it < max_iters and not (ep <= self.pos_tol and eo <= self.ori_tol):
            try:
                self.step()
            except mink.NoSolutionFound:
                log.debug("IK QP found no solution at iteration %d", it)
                break
            it += 1
            ep, eo = self.errors(target)
        qpos = self.config.q.copy()
        ok = ep <= self.pos_tol and eo <= self.ori_tol
        return IKResult(qpos, qpos[self.qadr].copy(), ep, eo, it, ok)


def _score(res: IKResult) -> float:
    """Ranking of IK results: converged first, then by a weighted error [m]."""
    return (0.0 if res.converged else 1.0) + res.position_error + 0.1 * res.orientation_error
