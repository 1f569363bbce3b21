"""Depth images of a structured-light camera: the pinhole model, back-projection, the noise.

A :class:`DepthImage` is what one camera measured: a depth per pixel (distance along the optical
axis [m], NaN where the sensor returned nothing), the instance label per pixel (MuJoCo's
segmentation, the stand-in for an instance segmenter: the geom id, -1 for none) and the camera's
intrinsics and pose. Pixel (u, v) is column u, row v from the top-left; MuJoCo cameras look along
their -z axis with x right and y up, so pixel centre (u + 0.5, v + 0.5) at depth z is the camera
point ((u + 0.5 - cx) z / f, -(v + 0.5 - cy) z / f, -z).

Noise (:func:`add_noise`, the structured-light model of a Kinect-class sensor): zero-mean
Gaussian depth error of standard deviation ``sigma_k * z**2``; a pixel drops out (NaN) with a
probability rising linearly from 0 at ``grazing_start`` to 1 at ``grazing_end`` of the angle
between its viewing ray and the surface normal (estimated from the rendered depth's neighbours, so
depth discontinuities, the steepest of slopes, lose their edge pixels too); depths outside
``near .. far`` are dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robots.profiles import DepthSensor

FloatImage = NDArray[np.floating[Any]]  # (h, w) [m]: rendered float64 or measured float32


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics: focal length f [px] (square pixels), principal point (cx, cy) [px],
    image size (width, height) [px]."""

    f: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def of(cls, fovy_deg: float, width: int, height: int) -> Intrinsics:
        """From a vertical field of view [deg] and an image size (MuJoCo's camera model)."""
        f = (height / 2.0) / math.tan(math.radians(fovy_deg) / 2.0)
        return cls(f, width / 2.0, height / 2.0, width, height)

    def project(self, p_cam: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pixel coordinates (n, 2) (u, v, continuous) of camera-frame points (n, 3)."""
        z = -p_cam[:, 2]
        u = p_cam[:, 0] * self.f / z + self.cx
        v = -p_cam[:, 1] * self.f / z + self.cy
        return np.stack([u, v], axis=1)


@dataclass(frozen=True, eq=False)
class DepthImage:
    """One camera's measurement: ``depth`` (h, w) [m] (NaN: no return), ``labels`` (h, w) geom
    ids (-1: nothing), intrinsics, camera rotation ``rot`` (3, 3) and position ``pos`` (3,) in
    the world (camera frame to world)."""

    camera: int
    depth: FloatImage
    labels: NDArray[np.int32]
    intrinsics: Intrinsics
    rot: NDArray[np.float64]
    pos: NDArray[np.float64]

    def camera_points(self) -> NDArray[np.float64]:
        """Camera-frame points (h, w, 3) of every pixel [m] (NaN where depth is NaN)."""
        k = self.intrinsics
        h, w = self.depth.shape
        u = np.arange(w) + 0.5
        v = np.arange(h) + 0.5
        z = self.depth.astype(np.float64)
        x = (u[None, :] - k.cx) / k.f * z
        y = -(v[:, None] - k.cy) / k.f * z
        return np.stack([x, y, -z], axis=-1)

    def points(self, mask: NDArray[np.bool_]) -> NDArray[np.float64]:
        """World points (n, 3) [m] of the pixels of ``mask`` (h, w), in row-major order (NaN
        where depth is NaN): only those pixels are back-projected (a whole image's points are
        7 MB at 640 x 480)."""
        return self.points_at(*np.nonzero(mask))

    def points_at(self, vs: NDArray[np.intp], us: NDArray[np.intp]) -> NDArray[np.float64]:
        """World points (n, 3) [m] of the pixels at rows ``vs`` (n,) and columns ``us`` (n,)."""
        k = self.intrinsics
        z = self.depth[vs, us].astype(np.float64)
        x = (us + 0.5 - k.cx) / k.f * z
        y = -(vs + 0.5 - k.cy) / k.f * z
        return np.asarray(np.stack([x, y, -z], axis=1) @ self.rot.T + self.pos)


def grazing_angles(depth: FloatImage, intrinsics: Intrinsics) -> NDArray[np.float32]:
    """Angle (h, w) [rad] between each pixel's viewing ray and the surface normal estimated from
    its right and lower neighbours in ``depth`` (pi/2 where a neighbour is missing, and on the
    last row and column).

    The cross product of the two neighbour steps, written out for the pinhole model: with the
    ray r = (a, b, -1) of pixel (u, v) (a = (u + 0.5 - cx) / f, b = -(v + 0.5 - cy) / f), the
    points z0 r, z1 (r + e_x / f), z2 (r - e_y / f) of the pixel and its right and lower
    neighbours give the normal n ~ (-g1, g2, b g2 - a g1 - 1) with g1 = f (z1 - z0) / z1,
    g2 = f (z2 - z0) / z2, and n . r = 1, so cos = 1 / (|n| |r|): a few float32 operations
    per pixel, no (h, w, 3) arrays."""
    k = intrinsics
    z = np.asarray(depth, dtype=np.float32)
    h, w = z.shape
    a = ((np.arange(w - 1, dtype=np.float32) + 0.5 - k.cx) / k.f)[None, :]
    b = (-(np.arange(h - 1, dtype=np.float32) + 0.5 - k.cy) / k.f)[:, None]
    z0, z1, z2 = z[:-1, :-1], z[:-1, 1:], z[1:, :-1]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        g1 = (z1 - z0) / z1
        g1 *= np.float32(k.f)
        g2 = (z2 - z0) / z2
        g2 *= np.float32(k.f)
        nz = b * g2 - a * g1 - np.float32(1.0)
        nz *= nz
        nz += g1 * g1
        nz += g2 * g2
        nz *= a * a + b * b + np.float32(1.0)
        cos = np.float32(1.0) / np.sqrt(nz)
    out = np.full((h, w), np.pi / 2, dtype=np.float32)
    out[:-1, :-1] = np.nan_to_num(np.arccos(np.clip(cos, 0.0, 1.0)), nan=np.pi / 2)
    return out


def add_noise(
    depth: FloatImage, intrinsics: Intrinsics, sensor: DepthSensor, rng: np.random.Generator
) -> NDArray[np.float32]:
    """The measured depth (h, w) [m] (float32) of a true ``depth`` image: range limits, grazing dropouts
    and depth noise of standard deviation ``sigma_k * z**2`` (see the module docstring)."""
    angle = np.degrees(grazing_angles(depth, intrinsics))
    span = max(sensor.grazing_end - sensor.grazing_start, 1e-9)
    p_drop = np.clip((angle - sensor.grazing_start) / span, 0.0, 1.0)
    dropped = rng.random(depth.shape, dtype=np.float32) < p_drop
    del angle, p_drop
    out = np.array(depth, dtype=np.float32)
    noise = rng.standard_normal(depth.shape, dtype=np.float32)
    noise *= np.float32(sensor.sigma_k)
    noise *= out
    noise *= out
    dropped |= (out < sensor.near) | (out > sensor.far)
    out += noise
    out[dropped] = np.nan
    return out
