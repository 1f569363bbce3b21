"""Detections from rendered depth images: tabletop segmentation of a Kinect-class point cloud.

For every perception camera of the robot, one depth image and one instance-label image are
rendered (:mod:`robots.sim.sensing.depth_renderer`), the depth gets the sensor's noise
(:mod:`robots.sim.sensing.depth`) and is back-projected to world points. Then, as the tabletop
object detector of the system this project follows:

1. the support planes: each known surface's labelled points, RANSAC and a least-squares refit
   (:mod:`robots.sim.sensing.plane`): that measures the surface's height and tilt;
2. the objects: each object label's points (the instance segmenter's stand-in) split into
   clusters (8-connected pixels; the largest and those within the object's diagonal of it are
   the object, stray flying pixels are not); fewer than ``MIN_PIXELS`` valid pixels: not seen;
3. a box of the object's known size fitted on the plane under it (:mod:`robots.sim.sensing.boxfit`);
   the plane under it is a surface seen within ``NEAR`` of the object whose height fits the box's
   top; none: the object is reported with no surface and its points' centroid as position (held
   in a gripper, lying on something unknown).

Occlusion and the field of view come from the images only: what is hidden has no pixels, what
is cut by a nearer surface or the image border is found at the mask's boundary.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from domain.world.pose import Pose
from robots.profiles import DepthSensor
from robots.sim.sensing.boxfit import BoxFit, FitStatus, fit_box
from robots.sim.sensing.depth import DepthImage, Intrinsics, add_noise
from robots.sim.sensing.depth_renderer import DepthRenderer
from robots.sim.sensing.plane import Plane, fit_plane
from skills.primitives import Detection

MIN_PIXELS = 40  # valid pixels for an object to count as seen
MIN_CLUSTER = 8  # [px] smaller clusters are flying pixels
NEAR = 0.15  # [m] beyond the object's half diagonal, where its support must have been seen
PLANE_SAMPLES = 3000  # surface points a plane is fitted to (subsampled)
DEPTH_STEP = 0.01  # [m] a neighbour nearer than this is in front (the mask is cut there)
CUT_RADIUS = 3  # [px] how far across the mask's boundary what is in front is looked for
CUT_PARTIAL = 0.5  # of the mask's boundary next to something nearer or the image border: a view
# in part (Detection.partial) even where the box fit found its extents whole (6 robots seed 7:
# 0.57 of it cut, a heading 36 deg off, an empty grasp)
OWN_PARTIAL = 0.1  # of it next to the robot's own body: a view in part, behind an arm that can
# move (4 robots seed 14: a Little Helper's gripper, in the transport posture before its mast
# camera, cut 0.48 of the outline, all of the cut: 26 mm and 30 deg off, an empty grasp)


@dataclass(frozen=True)
class Target:
    """A detectable box: object id, its geom ids and size (x, y, z) [m]."""

    object_id: str
    geoms: tuple[int, ...]
    size: tuple[float, float, float]


@dataclass(frozen=True)
class Estimate:
    """What one camera made of one object: the detection's estimate (pose None when not
    fitted), the fit's status, valid pixels, camera-to-centre distance [m] and the fraction of
    the mask's boundary next to something nearer or the image border."""

    object_id: str
    camera: int
    status: str
    pose: Pose | None
    surface: str | None
    pixels: int
    distance: float
    cut: float
    truncated: bool = False
    own_cut: float = 0.0  # of the mask's boundary next to the robot's own body, nearer

    @property
    def partial(self) -> bool:
        """Only part of it in view: a side truncated, much of its outline next to something
        nearer, or some of it behind the robot's own body (an arm the robot can move away)."""
        return self.truncated or self.cut >= CUT_PARTIAL or self.own_cut >= OWN_PARTIAL

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {"object": self.object_id, "camera": self.camera}
        out |= {"status": self.status, "surface": self.surface, "pixels": self.pixels}
        out |= {"distance_m": round(self.distance, 3), "cut": round(self.cut, 3)}
        out["truncated"] = self.truncated
        out["own_cut"] = round(self.own_cut, 3)
        if self.pose is not None:
            out["xyz"] = [round(float(v), 4) for v in self.pose.t]
            out["yaw_deg"] = round(math.degrees(self.pose.yaw), 2)
        return out


class ImagePerception:
    """Detections from the depth images of one robot's cameras (noise from ``rng``)."""

    def __init__(
        self, model: mujoco.MjModel, renderer: DepthRenderer, rng: np.random.Generator
    ) -> None:
        self.model, self.renderer, self.rng = model, renderer, rng
        self.last: tuple[Estimate, ...] = ()  # the estimates of the last detect
        self._log: list[Estimate] = []  # every estimate since the last drain
        self._frame: Hashable = None  # what the last detect looked at (joints, cameras, ...)

    def capture(
        self, data: mujoco.MjData, cameras: Sequence[tuple[int, DepthSensor]]
    ) -> tuple[DepthImage, ...]:
        """Measured (noisy) depth images of ``cameras`` (id, sensor) for the state of ``data``
        (kinematics and cameras current)."""
        out = []
        for cam, s in cameras:
            depth, labels = self.renderer.render(data.qpos, [cam], s.width, s.height)[0]
            k = Intrinsics.of(float(self.model.cam_fovy[cam]), s.width, s.height)
            noisy = add_noise(depth, k, s, self.rng)
            rot = data.cam_xmat[cam].reshape(3, 3).copy()
            out.append(DepthImage(cam, noisy, labels, k, rot, data.cam_xpos[cam].copy()))
        return tuple(out)

    def detect(
        self,
        data: mujoco.MjData,
        cameras: Sequence[tuple[int, DepthSensor]],
        targets: Sequence[Target],
        surface_of: Mapping[int, str],
        own: Sequence[int] = (),
    ) -> tuple[Detection, ...]:
        """Detections of the targets seen in any camera's image (per object, the estimate of
        the camera that saw most of it, a fitted one first); ``own``: the robot's own geoms
        (its self-filter: where they have no depth, they are nearer than the sensor measures).

        The images are a function of the joint positions only (nothing else moves in the
        scene), so asked again before anything moved (no physics step, no camera turned: the
        checks after one skill and before the next, a scan's looks from where it stands) the
        cameras give the frame they gave, and its detections are returned again (the trace
        does not count them twice)."""
        frame = (data.qpos.tobytes(), *cameras, *targets, *surface_of.items(), *own)
        if frame != self._frame:
            self._frame = frame
            self.last = self._estimates(data, cameras, targets, surface_of, own)
            self._log += self.last
        return tuple(
            Detection(e.object_id, e.pose, e.surface, e.partial, e.own_cut >= OWN_PARTIAL)
            for e in self.last
            if e.pose is not None
        )

    def _estimates(
        self,
        data: mujoco.MjData,
        cameras: Sequence[tuple[int, DepthSensor]],
        targets: Sequence[Target],
        surface_of: Mapping[int, str],
        own: Sequence[int],
    ) -> tuple[Estimate, ...]:
        """Per object, the best estimate of the cameras' new images."""
        best: dict[str, Estimate] = {}
        for cam in cameras:  # one image at a time: none is kept past its camera's estimates
            (img,) = self.capture(data, [cam])
            planes = _planes(img, surface_of, cam[1], self.rng)
            for t in targets:
                e = _estimate(img, t, planes, own)
                if e is not None and _better(e, best.get(t.object_id)):
                    best[t.object_id] = e
        return tuple(best.values())

    def drain(self) -> list[Estimate]:
        """Every estimate made since the last drain."""
        out, self._log = self._log, []
        return out


def _better(e: Estimate, other: Estimate | None) -> bool:
    if other is None:
        return True

    def rank(x: Estimate) -> tuple[bool, bool, bool, int]:
        return (x.pose is not None, x.surface is not None, not x.truncated, x.pixels)

    return rank(e) > rank(other)


def _planes(
    img: DepthImage, surface_of: Mapping[int, str], sensor: DepthSensor, rng: np.random.Generator
) -> dict[str, Plane]:
    """The support plane of every known surface with enough points in ``img``."""
    valid = np.isfinite(img.depth)
    out: dict[str, Plane] = {}
    for geom, sid in surface_of.items():
        mask = valid & (img.labels == geom)
        if mask.sum() < 50:
            continue
        vs, us = np.nonzero(mask)
        if len(vs) > PLANE_SAMPLES:  # subsampled before back-projection
            pick = np.sort(rng.choice(len(vs), PLANE_SAMPLES, replace=False))
            vs, us = vs[pick], us[pick]
        p = img.points_at(vs, us)
        z = float(np.median(img.depth[vs, us]))
        plane = fit_plane(p, max(0.004, 3 * sensor.sigma_k * z * z), rng)
        if plane is not None:
            out[sid] = plane
    return out


def _estimate(
    img: DepthImage, t: Target, planes: Mapping[str, Plane], own: Sequence[int] = ()
) -> Estimate | None:
    """The estimate of target ``t`` from ``img``; None when it has no pixels at all."""
    mask = np.isin(img.labels, t.geoms)
    if not mask.any():
        return None
    pts = _object_points(img, mask, t.size)
    hidden_px, near, by_own = _cut_boundary(img, mask, own)
    boundary = max(int((mask & ~ndimage.binary_erosion(mask)).sum()), 1)
    cut, own_cut = float(hidden_px.sum()) / boundary, float(by_own.sum()) / boundary
    n = len(pts)
    dist = float(np.linalg.norm(pts.mean(axis=0) - img.pos)) if n else math.inf
    if n < MIN_PIXELS:
        return Estimate(
            t.object_id, img.camera, "too few pixels", None, None, n, dist, cut, own_cut=own_cut
        )
    hidden = _points_at(img, hidden_px, near)
    fit, surface = _support(pts, planes, t.size, hidden, img.pos)
    if fit is None or fit.pose is None:
        status = fit.status.value if fit is not None else "no support plane seen"
        if fit is not None and fit.status in (FitStatus.SIZE_MISMATCH, FitStatus.TOO_HIDDEN):
            return Estimate(
                t.object_id, img.camera, status, None, None, n, dist, cut, own_cut=own_cut
            )
        c = pts.mean(axis=0)
        pose = Pose.from_xyz_yaw(float(c[0]), float(c[1]), float(c[2]), 0.0)
        return Estimate(t.object_id, img.camera, status, pose, None, n, dist, cut, own_cut=own_cut)
    dist = float(np.linalg.norm(fit.pose.t - img.pos))
    part = any(fit.truncated)
    return Estimate(
        t.object_id, img.camera, fit.status.value, fit.pose, surface, n, dist, cut, part, own_cut
    )


def _support(
    pts: NDArray[np.float64],
    planes: Mapping[str, Plane],
    size: tuple[float, float, float],
    hidden: NDArray[np.float64],
    eye: NDArray[np.float64],
) -> tuple[BoxFit | None, str | None]:
    """The best box fit over the planes seen near the points, and that plane's surface (``eye``:
    the camera's position)."""
    xy = pts[:, :2].mean(axis=0)
    radius = math.hypot(size[0], size[1]) / 2 + NEAR
    fits = [
        (fit_box(pts, p, size, hidden, eye), sid) for sid, p in planes.items() if p.near(xy, radius)
    ]
    if not fits:
        return None, None
    ok = [(f, sid) for f, sid in fits if f.ok]
    if ok:
        return min(ok, key=lambda fs: abs(fs[0].top - size[2]))
    return fits[0][0], None


def _object_points(
    img: DepthImage, mask: NDArray[np.bool_], size: tuple[float, float, float]
) -> NDArray[np.float64]:
    """World points (n, 3) of the object's valid pixels: its 8-connected clusters, the largest
    and those whose points lie within the object's diagonal of it (the rest are flying
    pixels)."""
    valid = mask & np.isfinite(img.depth)
    labels, n = ndimage.label(valid, structure=np.ones((3, 3)))
    pts = img.points(valid)
    if n <= 1:
        return pts
    of = labels[valid]  # each point's cluster, in the points' (row-major) order
    counts = np.bincount(of, minlength=n + 1)
    keep = np.zeros(n + 1, dtype=bool)
    main = int(np.argmax(counts[1:])) + 1
    centre = np.median(pts[of == main], axis=0)
    diag = float(np.linalg.norm(size))
    for k in range(1, n + 1):
        if counts[k] >= MIN_CLUSTER:
            c = np.median(pts[of == k], axis=0)
            keep[k] = bool(np.linalg.norm(c - centre) <= diag)
    return pts[keep[of]]


def _cut_boundary(
    img: DepthImage, mask: NDArray[np.bool_], own: Sequence[int] = ()
) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
    """The pixels of ``mask``'s boundary where a part of the object may be hidden: on the image
    border, or within ``CUT_RADIUS`` px of a valid pixel of something else nearer (by
    ``DEPTH_STEP``) than the object's nearest valid pixel within that radius (a depth edge's own
    pixels drop out, so what is in front is looked for a few pixels across), or of a pixel of
    the robot's ``own`` geoms with no depth (an arm too near the camera to be measured); and
    that nearest object depth per pixel [m] (inf where none), the depth the hidden boundary is
    placed at; and the boundary pixels among the first that the robot's own body is in front
    of."""
    h, w = mask.shape
    vs, us = np.nonzero(mask)
    r = CUT_RADIUS + 1
    v0, v1 = max(0, int(vs.min()) - r), min(h, int(vs.max()) + r + 1)
    u0, u1 = max(0, int(us.min()) - r), min(w, int(us.max()) + r + 1)
    m, d = mask[v0:v1, u0:u1], img.depth[v0:v1, u0:u1]
    valid = np.isfinite(d)
    size = 2 * CUT_RADIUS + 1
    seen = ndimage.minimum_filter(np.where(m & valid, d, np.inf), size=size, mode="nearest")
    front = np.where(~m & valid, d, np.inf)
    mine = np.isin(img.labels[v0:v1, u0:u1], own) & ~m if len(own) else np.zeros_like(m)
    front[mine & ~valid] = 0.0
    other = ndimage.minimum_filter(front, size=size, mode="nearest")
    edge = m & ~ndimage.binary_erosion(m, border_value=1)
    crop = edge & np.isfinite(seen) & (other < seen - DEPTH_STEP)
    own_front = ndimage.minimum_filter(np.where(mine, front, np.inf), size=size, mode="nearest")
    by_own = np.zeros_like(mask)
    by_own[v0:v1, u0:u1] = crop & (own_front < seen - DEPTH_STEP)
    cut = np.zeros_like(mask)
    cut[v0:v1, u0:u1] = crop
    cut[0, :] |= mask[0, :]
    cut[-1, :] |= mask[-1, :]
    cut[:, 0] |= mask[:, 0]
    cut[:, -1] |= mask[:, -1]
    near = np.full(mask.shape, np.inf)
    near[v0:v1, u0:u1] = seen
    return cut, near, by_own


def _points_at(
    img: DepthImage, pixels: NDArray[np.bool_], depth: NDArray[np.float64]
) -> NDArray[np.float64]:
    """World points (n, 3) of the ``pixels`` (h, w) with finite ``depth`` (h, w) [m] there."""
    k = img.intrinsics
    vs, us = np.nonzero(pixels & np.isfinite(depth))
    z = depth[vs, us]
    cam = np.stack([(us + 0.5 - k.cx) / k.f * z, -(vs + 0.5 - k.cy) / k.f * z, -z], axis=1)
    return np.asarray(cam @ img.rot.T + img.pos)
