"""Rigid transforms in SE(3), with numpy only.

A :class:`Pose` maps points from its own frame into its parent frame:
``p_parent = R @ p_local + t``. Quaternions are (w, x, y, z), unit norm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


def _quat_mul(
    a: tuple[float, float, float, float], b: tuple[float, float, float, float]
) -> tuple[float, float, float, float]:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )


def quat_from_matrix(m: Vec) -> Vec:
    """Unit quaternion (w, x, y, z) of a 3x3 rotation matrix, with w >= 0."""
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    out = np.array(q) / np.linalg.norm(q)
    return out if out[0] >= 0 else -out


@dataclass(frozen=True)
class Pose:
    """A frame in its parent: ``position`` [m] (3,), ``quat`` (w, x, y, z) (4,).

    Stored as tuples so that a Pose is hashable and serialises to JSON as plain numbers.
    """

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        # plain floats, not numpy: a pose is built per step of every plan's durations, and
        # numpy's call overhead on 3- and 4-vectors was most of its time
        try:
            x, y, z = map(float, self.position)
            qw, qx, qy, qz = map(float, self.quat)
        except (TypeError, ValueError):
            raise ValueError(f"invalid pose: position={self.position}, quat={self.quat}") from None
        n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        if not math.isfinite(n) or n < 1e-9:
            raise ValueError(f"invalid pose: position={self.position}, quat={self.quat}")
        if qw < 0:
            n = -n
        object.__setattr__(self, "position", (x, y, z))
        object.__setattr__(self, "quat", (qw / n, qx / n, qy / n, qz / n))

    # construction -------------------------------------------------------------------------
    @staticmethod
    def from_xyz_yaw(x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> Pose:
        """A pose at (x, y, z) [m] turned by ``yaw`` [rad] about +z."""
        return Pose((x, y, z), (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)))

    @staticmethod
    def from_matrix(m: Vec) -> Pose:
        """From a 4x4 homogeneous transform."""
        return Pose(tuple(m[:3, 3]), tuple(quat_from_matrix(m[:3, :3])))

    @staticmethod
    def from_rotation(rotation: Vec, position: Vec | tuple[float, float, float]) -> Pose:
        """From a 3x3 rotation matrix and a position [m]."""
        return Pose(tuple(np.asarray(position, float)), tuple(quat_from_matrix(rotation)))

    # views --------------------------------------------------------------------------------
    @property
    def t(self) -> Vec:
        """Position [m], shape (3,)."""
        return np.array(self.position)

    @property
    def rotation(self) -> Vec:
        """Rotation matrix, shape (3, 3)."""
        w, x, y, z = self.quat
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )

    @property
    def matrix(self) -> Vec:
        """Homogeneous transform, shape (4, 4)."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = self.position
        return m

    @property
    def yaw(self) -> float:
        """Heading [rad] of the frame's x axis projected on the parent's xy plane."""
        w, x, y, z = self.quat
        return math.atan2(2 * (x * y + z * w), 1 - 2 * (y * y + z * z))

    # algebra ------------------------------------------------------------------------------
    def __matmul__(self, other: Pose) -> Pose:
        """Composition: ``(a @ b)`` maps b's frame through a into a's parent."""
        return Pose(self._apply(other.position), _quat_mul(self.quat, other.quat))

    def _apply(self, p: tuple[float, float, float]) -> tuple[float, float, float]:
        """``R @ p + t`` in plain floats (the rotation of :attr:`rotation`)."""
        w, x, y, z = self.quat
        px, py, pz = p
        tx, ty, tz = self.position
        return (
            (1 - 2 * (y * y + z * z)) * px
            + 2 * (x * y - z * w) * py
            + 2 * (x * z + y * w) * pz
            + tx,
            2 * (x * y + z * w) * px
            + (1 - 2 * (x * x + z * z)) * py
            + 2 * (y * z - x * w) * pz
            + ty,
            2 * (x * z - y * w) * px
            + 2 * (y * z + x * w) * py
            + (1 - 2 * (x * x + y * y)) * pz
            + tz,
        )

    def inverse(self) -> Pose:
        w, x, y, z = self.quat
        back = Pose((0.0, 0.0, 0.0), (w, -x, -y, -z))
        tx, ty, tz = self.position
        return Pose(back._apply((-tx, -ty, -tz)), back.quat)

    def apply(self, point: Vec | tuple[float, float, float]) -> Vec:
        """A point [m] given in this frame, expressed in the parent frame."""
        x, y, z = map(float, point)
        return np.array(self._apply((x, y, z)))

    def distance(self, other: Pose) -> float:
        """Euclidean distance [m] between the origins."""
        return math.dist(self.position, other.position)

    def angle_to(self, other: Pose) -> float:
        """Rotation angle [rad] between the two orientations, in [0, pi]."""
        d = abs(sum(a * b for a, b in zip(self.quat, other.quat, strict=True)))
        return 2.0 * math.acos(min(1.0, d))
