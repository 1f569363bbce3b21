"""A box of known size fitted to the points a camera saw of it, resting on a fitted plane.

The points (top face and the side faces in view) are measured as heights above the support
plane and as coordinates in it. Resting: the highest points (97th percentile of the heights) are
within ``HEIGHT_TOL`` of the known height. The footprint's heading is the one of least
bounding-rectangle area (the side faces project onto the edges; a search over 0 .. 90 deg, then
refined); its extents (0.5th .. 99.5th percentile) are checked against the known length and
width: longer than ``SIZE_TOL`` beyond the known size is a mismatch (not this object); shorter
than ``TRUNCATED`` means a part is hidden, and the centre is put the known half size in from the
end the camera saw whole (the other end is the one the hidden part's boundary pixels, next to a
nearer surface or the image border, lie clearly closest to; without such a sign, the end away
from the camera: a part neither seen nor cut off lies behind the faces seen); cut along both
axes, or with no sign of where, it is too hidden to fit. The heading is canonical: in (-90, 90] deg
(in (-45, 45] for a square footprint), as a box looks the same turned half a turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.sim.sensing.plane import Plane, Points
from skills.primitives import SQUARE_M  # a square footprint: the skills' doubt reads it too

HEIGHT_TOL = 0.025  # [m] top of the points vs the known height, for resting on the plane
SIZE_TOL = 0.02  # [m] an extent longer than the known size by this is a mismatch
TRUNCATED = 0.012  # [m] an extent shorter than the known size by this is partly hidden
CLEAR = 0.5  # hidden points this much nearer one end (mean distance) say the part is cut there
COARSE = np.deg2rad(np.arange(0.0, 90.0, 1.0))
HEADING_POINTS = 2000  # the heading search reads at most this many points (evenly subsampled)


class FitStatus(Enum):
    FITTED = "fitted"
    NOT_RESTING = "not resting on the plane"
    SIZE_MISMATCH = "larger than the known size"
    TOO_HIDDEN = "too much of it hidden"


@dataclass(frozen=True)
class BoxFit:
    """A fit: status; pose of the box centre (world); extents seen (length, width) [m] along the
    box's x and y; top height above the plane [m]; whether each axis was truncated."""

    status: FitStatus
    pose: Pose | None = None
    extent: tuple[float, float] = (0.0, 0.0)
    top: float = 0.0
    truncated: tuple[bool, bool] = (False, False)

    @property
    def ok(self) -> bool:
        return self.status is FitStatus.FITTED


def fit_box(
    points: Points,
    plane: Plane,
    size: tuple[float, float, float],
    hidden: Points,
    eye: NDArray[np.float64] | None = None,
) -> BoxFit:
    """Fit the upright box of ``size`` (x, y, z) [m] to ``points`` (n, 3) seen of it on
    ``plane``; ``hidden`` (m, 3): the object's boundary points next to something nearer or the
    image border (where a part of it may be hidden); ``eye`` (3,): the camera's position (where
    the hidden points say nothing clear, the part not seen is the one away from it)."""
    h = plane.height(points)
    top = float(np.percentile(h, 97))
    if abs(top - size[2]) > HEIGHT_TOL:
        return BoxFit(FitStatus.NOT_RESTING, top=top)
    e1, e2 = _basis(plane.normal)
    q = np.stack([points @ e1, points @ e2], axis=1)
    theta = _heading(q)
    axes = np.array([[math.cos(theta), math.sin(theta)], [-math.sin(theta), math.cos(theta)]])
    lo, hi = _span(q, axes)
    ext = hi - lo
    if abs(ext[0] - size[0]) + abs(ext[1] - size[1]) > abs(ext[0] - size[1]) + abs(
        ext[1] - size[0]
    ):
        axes = np.array([axes[1], -axes[0]])  # a quarter turn: the box's x along the other axis
        lo, hi = _span(q, axes)
        ext = hi - lo
    if ext[0] > size[0] + SIZE_TOL or ext[1] > size[1] + SIZE_TOL:
        return BoxFit(FitStatus.SIZE_MISMATCH, extent=(float(ext[0]), float(ext[1])), top=top)
    th = (
        (np.stack([hidden @ e1, hidden @ e2], axis=1) @ axes.T) if len(hidden) else np.empty((0, 2))
    )
    te = None if eye is None else axes @ np.array([eye @ e1, eye @ e2])
    centre2, cut = [], []
    for k in range(2):
        c, truncated = _centre(
            float(lo[k]), float(hi[k]), size[k], th[:, k], None if te is None else float(te[k])
        )
        centre2.append(c)
        cut.append(truncated)
    if all(cut) or any(c is None for c in centre2):
        return BoxFit(FitStatus.TOO_HIDDEN, extent=(float(ext[0]), float(ext[1])), top=top)
    c2 = axes.T @ np.array(centre2)
    centre = e1 * c2[0] + e2 * c2[1] + plane.normal * (plane.d + size[2] / 2)
    x_axis = e1 * axes[0, 0] + e2 * axes[0, 1]
    pose = _pose(centre, x_axis, plane.normal, abs(size[0] - size[1]) < SQUARE_M)
    return BoxFit(FitStatus.FITTED, pose, (float(ext[0]), float(ext[1])), top, (cut[0], cut[1]))


def _basis(n: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Two unit vectors spanning the plane of normal ``n``, the first along world x projected."""
    e1 = np.array([1.0, 0.0, 0.0]) - n * n[0]
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def _span(q: NDArray[np.float64], axes: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """The trimmed (0.5th .. 99.5th percentile) low and high ends (2,) [m] of plane points
    ``q`` (n, 2) along the rows of ``axes`` (2, 2)."""
    t = q @ axes.T
    return np.percentile(t, 0.5, axis=0), np.percentile(t, 99.5, axis=0)


def _heading(q: NDArray[np.float64]) -> float:
    """The footprint axis angle [rad] in [0, pi/2) of least trimmed bounding-rectangle area
    (over at most ``HEADING_POINTS`` of the points ``q`` (n, 2), evenly subsampled)."""
    q = q[:: max(1, -(-len(q) // HEADING_POINTS))]

    def areas(angles: NDArray[np.float64]) -> NDArray[np.float64]:
        c, s = np.cos(angles), np.sin(angles)
        u = q[:, :1] * c + q[:, 1:] * s  # (n, k)
        v = -q[:, :1] * s + q[:, 1:] * c
        du = np.percentile(u, 99, axis=0) - np.percentile(u, 1, axis=0)
        dv = np.percentile(v, 99, axis=0) - np.percentile(v, 1, axis=0)
        return np.asarray(du * dv)

    best = float(COARSE[int(np.argmin(areas(COARSE)))])
    fine = best + np.deg2rad(np.arange(-1.0, 1.0001, 0.05))
    return float(fine[int(np.argmin(areas(fine)))]) % (np.pi / 2)


def _centre(
    lo: float, hi: float, length: float, hidden: NDArray[np.float64], eye: float | None
) -> tuple[float | None, bool]:
    """The centre along one axis [m] (None: truncated with no sign of where) and whether the
    seen extent was truncated. Truncated, the hidden part is at the end the ``hidden`` points
    lie clearly nearer (their mean distance to it under ``CLEAR`` of that to the other end);
    else at the end away from the camera (``eye``: its coordinate along the axis), a part not
    seen and not cut off by something nearer being behind the faces seen."""
    if hi - lo >= length - TRUNCATED:
        return (lo + hi) / 2, False
    to_lo = float(np.mean(np.abs(hidden - lo))) if len(hidden) else math.inf
    to_hi = float(np.mean(np.abs(hidden - hi))) if len(hidden) else math.inf
    if to_lo < CLEAR * to_hi:
        lo_hidden = True
    elif to_hi < CLEAR * to_lo:
        lo_hidden = False
    elif eye is not None:
        lo_hidden = abs(eye - lo) > abs(eye - hi)
    else:
        return None, True
    return (hi - length / 2, True) if lo_hidden else (lo + length / 2, True)


def _pose(
    centre: NDArray[np.float64], x_axis: NDArray[np.float64], up: NDArray[np.float64], square: bool
) -> Pose:
    """The box pose with its x axis along ``x_axis`` (either way), heading canonical."""
    period = np.pi / 2 if square else np.pi
    yaw = math.atan2(x_axis[1], x_axis[0])
    yaw = (yaw + period / 2) % period - period / 2  # in [-period/2, period/2)
    x = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    x -= up * (x @ up)
    x /= np.linalg.norm(x)
    rot = np.stack([x, np.cross(up, x), up], axis=1)
    return Pose.from_rotation(rot, centre)
