"""Collision checking of an arm configuration in MuJoCo, on a private model and data copy.

The checker copies the model (so it may change contact filtering and margins) and owns an
MjData: checking never disturbs the simulation. Geoms are split in two classes:

* moving: collidable geoms of the arm subtree (from the first arm joint's body down, gripper
  included) and of the attached object, if any;
* static: every other collidable geom (the world, other objects, the robot's own base and torso).

In the copy, moving geoms collide with everything and static geoms only with moving ones, so
``mj_collision`` produces no static-static contacts. A contact is a collision when its distance
is under the threshold of its pair: ``clearance`` [m] for moving-vs-world, 0 for pairs inside
the robot. Ignored pairs: geoms of one body, links up to three apart (skipping bodies without
geoms; see :meth:`CollisionChecker._adjacent_bodies`), pairs inside the gripper, attached object vs gripper, and pairs of robot geoms
that collide at the reference configuration or in nearly every random sample (modelling
overlaps, the allowed-collision matrix of MoveIt's setup assistant).
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError
from domain.world.pose import Pose
from robots.sim.arm.ik import joint_bounds, joint_dofs

log = logging.getLogger(__name__)


class CollisionSetupError(BadInputError):
    """A collision-check request names a body that cannot be used as asked."""


def subtree(model: mujoco.MjModel, root: int) -> set[int]:
    """Body ids of ``root`` and all its descendants."""
    out = {root}
    for b in range(root + 1, model.nbody):
        if int(model.body_parentid[b]) in out:
            out.add(b)
    return out


def robot_root(model: mujoco.MjModel, body: int) -> int:
    """The ancestor of ``body`` that is a child of the world body."""
    while int(model.body_parentid[body]) != 0:
        body = int(model.body_parentid[body])
    return body


@dataclass(frozen=True)
class Attached:
    """A held box in the collision model: its body, the qpos address of the body's free joint,
    the body frame in the tool frame (``grasp``) and the body's geoms."""

    object_id: str
    body: int
    qadr: int
    grasp: Pose
    geoms: tuple[int, ...]


class CollisionChecker:
    """Checks configurations of ``arm_joints`` (1-dof joints) against the scene and the robot.

    tool_site: the tool frame (attached objects ride on it); gripper_body: root body of the
    gripper (pairs inside it are ignored); clearance: minimum distance [m] kept from the world.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        arm_joints: Sequence[str],
        tool_site: str,
        gripper_body: str,
        *,
        clearance: float = 0.015,
        samples: int = 200,
        seed: int = 0,
    ) -> None:
        self.model = copy.copy(model)
        self.data = mujoco.MjData(self.model)
        self.dofs, self.qadr = joint_dofs(model, arm_joints)
        self.bounds = joint_bounds(model, arm_joints)
        self.site = model.site(tool_site).id
        self.clearance = clearance
        first = int(model.jnt_bodyid[model.joint(arm_joints[0]).id])
        self.arm_bodies = subtree(model, first)
        self.robot_bodies = subtree(model, robot_root(model, first))
        self.gripper_bodies = subtree(model, model.body(gripper_body).id)
        self.collidable = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
        self.moving = self.collidable & np.isin(model.geom_bodyid, list(self.arm_bodies))
        self.links = self.moving & ~np.isin(model.geom_bodyid, list(self.gripper_bodies))
        self.attached: Attached | None = None
        self._synced = self.model.qpos0.copy()
        self._apply_classes()
        self.ignore = self._base_ignore()
        self.overlaps = self._learn_overlaps(samples, np.random.default_rng(seed))
        self.ignore |= self.overlaps
        self.thresh = self._thresholds()
        self._refresh()

    # setup ------------------------------------------------------------------------------------
    def _apply_classes(self) -> None:
        m = self.model
        m.geom_contype[:] = np.where(self.moving, 1, np.where(self.collidable, 2, 0))
        m.geom_conaffinity[:] = np.where(self.moving, 3, 0)
        m.geom_margin[:] = np.where(self.moving, self.clearance, 0.0)
        m.geom_gap[:] = 0.0
        self._body_bits()

    def _body_bits(self) -> None:
        """Body-level contact bits and margins (the broad phase filters on them): the OR / max
        over each body's geoms, as the compiler computes them."""
        m = self.model
        m.body_contype[:] = 0
        m.body_conaffinity[:] = 0
        np.bitwise_or.at(m.body_contype, m.geom_bodyid, m.geom_contype)
        np.bitwise_or.at(m.body_conaffinity, m.geom_bodyid, m.geom_conaffinity)
        m.body_margin[:] = 0.0
        np.maximum.at(m.body_margin, m.geom_bodyid, m.geom_margin)

    def _geom_bodies(self, bodies: set[int]) -> NDArray[np.bool_]:
        return np.isin(self.model.geom_bodyid, list(bodies))

    def _base_ignore(self) -> NDArray[np.bool_]:
        """(ngeom, ngeom) pairs never checked: same body, adjacent bodies, inside the gripper."""
        m = self.model
        body = m.geom_bodyid
        ign = body[:, None] == body[None, :]
        for a, b in self._adjacent_bodies():
            ign |= np.outer(body == a, body == b) | np.outer(body == b, body == a)
        grip = self._geom_bodies(self.gripper_bodies)
        ign |= np.outer(grip, grip)
        return ign

    def _adjacent_bodies(self, depth: int = 3) -> list[tuple[int, int]]:
        """Pairs (ancestor, body) in the robot at most ``depth`` geom-bearing links apart,
        skipping links without collision geoms.

        Depth 3, not 1, because the models are capsule approximations: the LWR's link-5
        capsule reaches past the J6 axis and meets the flange and F/T sensor at large J6
        angles, where the real links clear each other. Links further apart (gripper vs upper
        arm, arm vs base, torso, head, deck and mast) are checked."""
        m = self.model
        has_geom = np.bincount(m.geom_bodyid[self.collidable], minlength=m.nbody) > 0
        pairs = []
        for b in self.robot_bodies:
            p, seen = int(m.body_parentid[b]), 0
            while True:
                pairs.append((p, b))
                seen += bool(has_geom[p])
                if p == 0 or seen >= depth:
                    break
                p = int(m.body_parentid[p])
        return pairs

    def _robot_pairs_in_contact(self, q: NDArray[np.float64]) -> NDArray[np.bool_]:
        hits = np.zeros((self.model.ngeom, self.model.ngeom), dtype=bool)
        self._collide(q)
        n = self.data.ncon
        g, dist = self.data.contact.geom[:n], self.data.contact.dist[:n]
        robot = self._geom_bodies(self.robot_bodies)
        sel = (dist < 0) & robot[g[:, 0]] & robot[g[:, 1]]
        hits[g[sel, 0], g[sel, 1]] = True
        return hits | hits.T

    def _learn_overlaps(self, samples: int, rng: np.random.Generator) -> NDArray[np.bool_]:
        """Robot pairs colliding at the reference configuration or in >= 95% of ``samples``
        random configurations, shape (ngeom, ngeom)."""
        count = np.zeros((self.model.ngeom, self.model.ngeom))
        for _ in range(samples):
            count += self._robot_pairs_in_contact(rng.uniform(self.bounds[:, 0], self.bounds[:, 1]))
        always = count >= 0.95 * samples if samples > 0 else np.zeros_like(count, dtype=bool)
        out = always | self._robot_pairs_in_contact(self.model.qpos0[self.qadr].copy())
        log.debug("collision checker ignores %d overlapping robot geom pairs", int(out.sum()) // 2)
        return out

    def _thresholds(self) -> NDArray[np.float64]:
        """(ngeom, ngeom) distance [m] under which a contact of the pair is a collision."""
        robot = self._geom_bodies(self.robot_bodies)
        in_robot = np.outer(robot, robot)
        return np.where(in_robot, 0.0, self.clearance)

    def _refresh(self) -> None:
        """Flat per-pair thresholds (ngeom * ngeom,), -inf for ignored pairs."""
        self._thr = np.where(self.ignore, -np.inf, self.thresh).ravel()
        self._ign = self.ignore.ravel()
        self._ng = self.model.ngeom

    # attached object -----------------------------------------------------------------------
    def attach(self, object_id: str, body: str, grasp: Pose) -> None:
        """Carry the body ``body`` (the object's MuJoCo body, with a free joint) at ``grasp``
        (its frame in the tool frame)."""
        self.detach()
        bid = self.model.body(body).id
        jnt = int(self.model.body_jntadr[bid])
        if jnt < 0 or int(self.model.jnt_type[jnt]) != int(mujoco.mjtJoint.mjJNT_FREE):
            raise CollisionSetupError(f"body {body!r} has no free joint: it cannot be carried")
        geoms = tuple(int(g) for g in np.flatnonzero(self.model.geom_bodyid == bid))
        qadr = int(self.model.jnt_qposadr[jnt])
        self.attached = Attached(object_id, bid, qadr, grasp, geoms)
        idx = np.array(geoms, dtype=np.int64)
        self.model.geom_contype[idx], self.model.geom_conaffinity[idx] = 1, 3
        self.model.geom_margin[idx] = self.clearance
        self._body_bits()
        grip = self._geom_bodies(self.gripper_bodies)
        self.ignore[np.ix_(idx, np.flatnonzero(grip))] = True
        self.ignore[np.ix_(np.flatnonzero(grip), idx)] = True
        self._refresh()

    def detach(self) -> None:
        """Drop the attached object from the collision model (it becomes a static geom)."""
        if self.attached is None:
            return
        idx = list(self.attached.geoms)
        self.model.geom_contype[idx], self.model.geom_conaffinity[idx] = 2, 0
        self.model.geom_margin[idx] = 0.0
        self._body_bits()
        a = self.attached.qadr
        self.data.qpos[a : a + 7] = self._synced[a : a + 7]  # back where the scene has it
        self.ignore = self._base_ignore() | self.overlaps
        self.attached = None
        self._refresh()

    def _place_attached(self) -> None:
        """Put the carried body at tool @ grasp (its free joint) and redo the kinematics, so
        that every derived quantity the collision pipeline reads (bounding volumes included)
        follows; overwriting geom poses alone is not enough for the broad phase."""
        a, d = self.attached, self.data
        assert a is not None
        tool = Pose.from_rotation(d.site_xmat[self.site].reshape(3, 3), d.site_xpos[self.site])
        body = tool @ a.grasp
        d.qpos[a.qadr : a.qadr + 7] = (*body.position, *body.quat)
        mujoco.mj_kinematics(self.model, d)

    # checks -------------------------------------------------------------------------------
    def sync(self, qpos: NDArray[np.float64]) -> None:
        """Take the rest of the scene (other bodies, base, torso) from a full qpos (nq,)."""
        self.data.qpos[:] = qpos
        self._synced = np.array(qpos, dtype=float)

    def _collide(self, q: NDArray[np.float64]) -> None:
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        if self.attached is not None:
            self._place_attached()
        mujoco.mj_collision(self.model, self.data)

    def colliding_pairs(self, q: NDArray[np.float64], slack: float = 0.0) -> list[tuple[str, str]]:
        """Names of the geom pairs in collision at arm configuration ``q`` (k,).

        slack [m]: 0 checks the clearance; a positive slack is the relaxed check: only
        penetrations deeper than ``slack`` count."""
        g = self._bad_contacts(q, slack)
        return [(_geom_name(self.model, a), _geom_name(self.model, b)) for a, b in g]

    def is_valid(self, q: NDArray[np.float64], slack: float = 0.0) -> bool:
        """Whether arm configuration ``q`` (k,) is collision free (see :meth:`colliding_pairs`)."""
        return len(self._bad_contacts(q, slack)) == 0

    def link_collisions(self, q: NDArray[np.float64]) -> list[tuple[str, str]]:
        """The collisions at ``q`` (k,) (clearance checked) of the arm's links, the gripper and
        a held object aside: what a straight tool motion must keep clear of, as the wrist's force
        sensor cannot feel it."""
        g = self._bad_contacts(q, 0.0)
        g = g[self.links[g[:, 0]] | self.links[g[:, 1]]]
        return [(_geom_name(self.model, a), _geom_name(self.model, b)) for a, b in g]

    def _bad_contacts(self, q: NDArray[np.float64], slack: float) -> NDArray[np.int32]:
        """Geom pairs (c, 2) of the contacts that count as collisions at ``q``."""
        self._collide(q)
        if self.data.ncon == 0:
            return np.zeros((0, 2), dtype=np.int32)
        con = self.data.contact
        g = con.geom
        pair = g[:, 0] * self._ng + g[:, 1]
        if slack <= 0:
            return g[con.dist < self._thr[pair]]
        return g[~self._ign[pair] & (con.dist < -slack)]


def _geom_name(model: mujoco.MjModel, g: int) -> str:
    name = model.geom(int(g)).name
    return name or f"{model.body(int(model.geom_bodyid[g])).name}/geom{int(g)}"
