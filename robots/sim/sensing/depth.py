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
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from robots.profiles import DepthSensor

FloatImage = NDArray[np.float64]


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
        z = self.depth
        x = (u[None, :] - k.cx) / k.f * z
        y = -(v[:, None] - k.cy) / k.f * z
        return np.stack([x, y, -z], axis=-1)

    @cached_property
    def world_points(self) -> NDArray[np.float64]:
        """World points (h, w, 3) of every pixel [m] (NaN where depth is NaN), computed once."""
        return self.camera_points() @ self.rot.T + self.pos


def grazing_angles(depth: FloatImage, intrinsics: Intrinsics) -> FloatImage:
    """Angle (h, w) [rad] between each pixel's viewing ray and the surface normal estimated from
    its right and lower neighbours in ``depth`` (pi/2 where a neighbour is missing, and on the
    last row and column). Component-wise on the camera points (x, y, -z), the cross product
    of the two neighbour steps written out: a full image's worth of points per call."""
    k = intrinsics
    h, w = depth.shape
    px = ((np.arange(w) + 0.5 - k.cx) / k.f)[None, :] * depth
    py = (-(np.arange(h) + 0.5 - k.cy) / k.f)[:, None] * depth
    pz = -depth
    rx, ry, rz = px[:-1, :-1], py[:-1, :-1], pz[:-1, :-1]
    ux, uy, uz = px[:-1, 1:] - rx, py[:-1, 1:] - ry, pz[:-1, 1:] - rz
    vx, vy, vz = px[1:, :-1] - rx, py[1:, :-1] - ry, pz[1:, :-1] - rz
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    num = np.abs(nx * rx + ny * ry + nz * rz)
    den = np.sqrt((nx * nx + ny * ny + nz * nz) * (rx * rx + ry * ry + rz * rz))
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = num / den
    out = np.full((h, w), np.pi / 2)
    out[:-1, :-1] = np.nan_to_num(np.arccos(np.clip(cos, 0.0, 1.0)), nan=np.pi / 2)
    return out


def add_noise(
    depth: FloatImage, intrinsics: Intrinsics, sensor: DepthSensor, rng: np.random.Generator
) -> FloatImage:
    """The measured depth (h, w) [m] of a true ``depth`` image: range limits, grazing dropouts
    and depth noise of standard deviation ``sigma_k * z**2`` (see the module docstring)."""
    angle = np.degrees(grazing_angles(depth, intrinsics))
    span = max(sensor.grazing_end - sensor.grazing_start, 1e-9)
    p_drop = np.clip((angle - sensor.grazing_start) / span, 0.0, 1.0)
    out = depth + rng.normal(0.0, 1.0, depth.shape) * sensor.sigma_k * depth**2
    dropped = rng.random(depth.shape) < p_drop
    dropped |= (depth < sensor.near) | (depth > sensor.far)
    out[dropped] = np.nan
    return out
