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


def _quat_mul(a: Vec, b: Vec) -> Vec:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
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
        q = np.asarray(self.quat, dtype=float)
        n = float(np.linalg.norm(q))
        if len(self.position) != 3 or q.shape != (4,) or not math.isfinite(n) or n < 1e-9:
            raise ValueError(f"invalid pose: position={self.position}, quat={self.quat}")
        q = q / n
        if q[0] < 0:
            q = -q
        object.__setattr__(self, "position", tuple(float(v) for v in self.position))
        object.__setattr__(self, "quat", tuple(float(v) for v in q))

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
        r = self.rotation
        return math.atan2(r[1, 0], r[0, 0])

    # algebra ------------------------------------------------------------------------------
    def __matmul__(self, other: Pose) -> Pose:
        """Composition: ``(a @ b)`` maps b's frame through a into a's parent."""
        t = self.rotation @ other.t + self.t
        q = _quat_mul(np.array(self.quat), np.array(other.quat))
        return Pose(tuple(t), tuple(q))

    def inverse(self) -> Pose:
        r_t = self.rotation.T
        w, x, y, z = self.quat
        return Pose(tuple(-r_t @ self.t), (w, -x, -y, -z))

    def apply(self, point: Vec | tuple[float, float, float]) -> Vec:
        """A point [m] given in this frame, expressed in the parent frame."""
        return self.rotation @ np.asarray(point, float) + self.t

    def distance(self, other: Pose) -> float:
        """Euclidean distance [m] between the origins."""
        return float(np.linalg.norm(self.t - other.t))

    def angle_to(self, other: Pose) -> float:
        """Rotation angle [rad] between the two orientations, in [0, pi]."""
        d = abs(float(np.dot(self.quat, other.quat)))
        return 2.0 * math.acos(min(1.0, d))
