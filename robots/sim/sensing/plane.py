"""The support plane: RANSAC over a surface's points, then a least-squares refit of the inliers.

The plane is ``n . p = d`` with the unit normal ``n`` pointing up (n_z > 0); for a table, ``d``
is the measured height of its top [m] (when the table is level). What the camera saw of the
surface (its points' footprint) tells where an object may rest on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Points = NDArray[np.float64]  # (n, 3) [m]
MIN_POINTS = 50  # fewer surface points than this: no plane is fitted
ITERATIONS = 300  # RANSAC samples of three points (99% to draw three of a quarter's inliers once)
MAX_TILT = 0.26  # [rad] (15 deg) a support plane's normal from the vertical at most: a surface an
# object rests on is near level; a table's side faces (the same geom, so the same label) are not


@dataclass(frozen=True, eq=False)
class Plane:
    """A fitted plane: unit normal (3,) up, offset d [m], inlier count, rms residual [m], and the
    inliers' points subsampled (k, 3) [m] (where the surface was seen)."""

    normal: NDArray[np.float64]
    d: float
    inliers: int
    rms: float
    seen: Points

    def height(self, p: Points) -> NDArray[np.float64]:
        """Signed distance (n,) [m] of points (n, 3) above the plane."""
        return np.asarray(p @ self.normal - self.d, dtype=float)

    def near(self, xy: NDArray[np.float64], radius: float) -> bool:
        """Whether the surface was seen within ``radius`` [m] (horizontally) of ``xy`` (2,)."""
        dist = np.linalg.norm(self.seen[:, :2] - xy, axis=1)
        return bool(np.any(dist < radius))


def fit_plane(
    points: Points, threshold: float, rng: np.random.Generator, max_tilt: float = MAX_TILT
) -> Plane | None:
    """The plane with most points within ``threshold`` [m] (RANSAC) among those tilted at most
    ``max_tilt`` [rad] from level, refitted to its inliers by least squares (the smallest
    principal axis); None below ``MIN_POINTS`` points or inliers."""
    if len(points) < MIN_POINTS:
        return None
    a, b, c = points[rng.integers(0, len(points), (ITERATIONS, 3))].transpose(1, 0, 2)
    n = np.cross(b - a, c - a)  # (ITERATIONS, 3): every sample's normal at once
    norm = np.linalg.norm(n, axis=1)
    ok = norm > 1e-9  # a repeated or collinear sample spans no plane
    n[ok] /= norm[ok, None]
    keep = np.flatnonzero(ok & (np.abs(n[:, 2]) >= math.cos(max_tilt)))  # side faces: no supports
    if len(keep) == 0:
        return None
    offsets = np.einsum("ij,ij->i", a[keep], n[keep])
    counts = (np.abs(points @ n[keep].T - offsets) < threshold).sum(axis=0)  # (k,) inliers
    k = int(np.argmax(counts))
    best = np.abs(points @ n[keep[k]] - offsets[k]) < threshold
    if best.sum() < MIN_POINTS:
        return None
    return _refit(points[best])


def _refit(p: Points) -> Plane:
    c = p.mean(axis=0)
    n = np.linalg.svd(p - c, full_matrices=False)[2][2]
    n = n if n[2] >= 0 else -n
    d = float(n @ c)
    rms = float(np.sqrt(np.mean((p @ n - d) ** 2)))
    step = max(1, len(p) // 2000)
    return Plane(n, d, len(p), rms, p[::step].copy())
