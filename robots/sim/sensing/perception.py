"""Object detection from a robot's cameras: field of view, occlusion by ray casting, pose noise.

An object is seen when, for at least one of the cameras, at least ``min_points`` of its sample points (centre and the eight
corners pulled 20 % toward the centre) are inside the camera's frustum (vertical ``fovy`` of the
MuJoCo camera, horizontal from the image ``aspect``, depth ``near`` .. ``far``) and the ray
from the camera to the point first meets the object itself (``mujoco.mj_ray``). The robot's own
geoms never occlude: a ray that hits one is continued past it.

Pose noise (documented model choice, like a depth camera's tabletop segmentation): the
reported centre gets zero-mean Gaussian noise of ``sigma_pos`` = 3 mm per axis, the heading a
rotation about world z of ``sigma_yaw`` = 0.5 deg, drawn from a seeded generator.

The surface an object rests on is found by geometry: a ray straight down from its centre; if
the first geom hit belongs to a known surface and lies within ``rest_tol`` of the object's
lowest point, that surface is reported.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import product

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from skills.primitives import Detection

SIGMA_POS = 0.003  # [m] per axis
SIGMA_YAW = np.deg2rad(0.5)  # [rad]
GEOM_GROUPS = np.array([1, 1, 1, 0, 0, 0], dtype=np.uint8)  # rays see geom groups 0-2


@dataclass(frozen=True)
class Camera:
    """A camera: MuJoCo id, image aspect (width / height), depth range [m]."""

    cam_id: int
    aspect: float = 4.0 / 3.0
    near: float = 0.05
    far: float = 5.0


@dataclass(frozen=True)
class Target:
    """A detectable box: its object id, MuJoCo body id and half sizes (3,) [m]."""

    object_id: str
    body: int
    half: tuple[float, float, float]


@dataclass(frozen=True)
class NoiseModel:
    sigma_pos: float = SIGMA_POS
    sigma_yaw: float = SIGMA_YAW


def in_view(model: mujoco.MjModel, data: mujoco.MjData, cam: Camera, p: NDArray) -> bool:
    """Whether world point ``p`` (3,) lies inside the camera frustum."""
    r = data.cam_xmat[cam.cam_id].reshape(3, 3)
    x, y, z = r.T @ (np.asarray(p) - data.cam_xpos[cam.cam_id])
    depth = -z  # MuJoCo cameras look along their -z axis
    if not cam.near <= depth <= cam.far:
        return False
    ty = np.tan(np.deg2rad(model.cam_fovy[cam.cam_id]) / 2)
    return abs(y) <= depth * ty and abs(x) <= depth * ty * cam.aspect


def first_hit(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    origin: NDArray,
    direction: NDArray,
    skip_bodies: frozenset[int],
    exclude_body: int = -1,
) -> tuple[int, float]:
    """First geom (id, distance [m]) along a unit ray, passing through ``skip_bodies``;
    (-1, inf) when nothing is hit."""
    start, travelled = np.array(origin, float), 0.0
    geomid = np.zeros(1, dtype=np.int32)
    for _ in range(16):
        t = mujoco.mj_ray(model, data, start, direction, GEOM_GROUPS, 1, exclude_body, geomid)
        g = int(geomid[0])
        if t < 0 or g < 0:
            return -1, np.inf
        if int(model.geom_bodyid[g]) not in skip_bodies:
            return g, travelled + t
        step = t + 1e-4
        start, travelled = start + direction * step, travelled + step
    return -1, np.inf


def sample_points(data: mujoco.MjData, target: Target) -> NDArray[np.float64]:
    """Centre and eight shrunk corners of the box, world frame, shape (9, 3)."""
    c = data.xpos[target.body]
    r = data.xmat[target.body].reshape(3, 3)
    h = 0.8 * np.asarray(target.half)
    corners = [c + r @ (np.array(s) * h) for s in product((-1, 1), repeat=3)]
    return np.vstack([c, *corners])


def is_visible(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    cam: Camera,
    target: Target,
    robot_bodies: frozenset[int],
    min_points: int = 2,
) -> bool:
    """Whether at least ``min_points`` sample points of ``target`` are in view and unoccluded."""
    eye = data.cam_xpos[cam.cam_id].copy()
    seen = 0
    for p in sample_points(data, target):
        if not in_view(model, data, cam, p):
            continue
        v = p - eye
        dist = float(np.linalg.norm(v))
        g, t = first_hit(model, data, eye, v / dist, robot_bodies)
        if g < 0 or int(model.geom_bodyid[g]) == target.body or t >= dist - 1e-3:
            seen += 1
            if seen >= min_points:
                return True
    return False


def resting_surface(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    target: Target,
    surface_of: Mapping[int, str],
    rest_tol: float = 0.02,
) -> str | None:
    """The surface under the object (by a downward ray), or None."""
    c = data.xpos[target.body].copy()
    r = data.xmat[target.body].reshape(3, 3)
    low = float(np.abs(r[2]) @ np.asarray(target.half))  # half extent along world z
    g, t = first_hit(model, data, c, np.array([0.0, 0.0, -1.0]), frozenset(), target.body)
    if g < 0 or abs(t - low) > rest_tol:
        return None
    return surface_of.get(g)


def noisy_pose(data: mujoco.MjData, body: int, rng: np.random.Generator, noise: NoiseModel) -> Pose:
    """The body's pose with Gaussian position and heading noise."""
    p = data.xpos[body] + rng.normal(0.0, noise.sigma_pos, 3)
    yaw = rng.normal(0.0, noise.sigma_yaw)
    rz = Pose.from_xyz_yaw(0, 0, 0, yaw).rotation
    return Pose.from_rotation(rz @ data.xmat[body].reshape(3, 3), p)


def detect(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    cams: Sequence[Camera],
    targets: Sequence[Target],
    robot_bodies: frozenset[int],
    surface_of: Mapping[int, str],
    rng: np.random.Generator,
    *,
    surface: str | None = None,
    noise: NoiseModel | None = None,
) -> tuple[Detection, ...]:
    """Detections of the targets visible from any of ``cams`` (optionally only those resting on
    ``surface``)."""
    mujoco.mj_kinematics(model, data)
    mujoco.mj_camlight(model, data)
    noise = noise or NoiseModel()
    out = []
    for t in targets:
        if not any(is_visible(model, data, c, t, robot_bodies) for c in cams):
            continue
        on = resting_surface(model, data, t, surface_of)
        if surface is not None and on != surface:
            continue
        out.append(Detection(t.object_id, noisy_pose(data, t.body, rng, noise), on))
    return tuple(out)
