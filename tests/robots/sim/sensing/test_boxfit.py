"""Box fitting on a support plane: heading, centre, size checks, hidden parts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robots.sim.sensing.boxfit import FitStatus, fit_box
from robots.sim.sensing.plane import fit_plane

TABLE = 0.75


def _box_points(
    centre: tuple[float, float],
    yaw: float,
    size: tuple[float, float, float],
    rng: np.random.Generator,
) -> np.ndarray:
    """Noisy points (n, 3) on the top and the two -x/-y side faces of an upright box."""
    sx, sy, sz = size
    u, v = rng.uniform(-0.5, 0.5, (2, 1500))
    top = np.stack([u * sx, v * sy, np.full_like(u, sz)], axis=1)
    w = rng.uniform(0, 1, 1500)
    side_x = np.stack([np.full_like(u, -sx / 2), v * sy, w * sz], axis=1)
    side_y = np.stack([u * sx, np.full_like(u, -sy / 2), w * sz], axis=1)
    p = np.vstack([top, side_x, side_y])
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return p @ rot.T + [centre[0], centre[1], TABLE] + rng.normal(0, 0.0015, p.shape)


def _table(rng: np.random.Generator):  # type: ignore[no-untyped-def]
    xy = rng.uniform(0.5, 2.0, (3000, 2))
    pts = np.column_stack([xy, TABLE + rng.normal(0, 0.0015, 3000)])
    plane = fit_plane(pts, 0.005, rng)
    assert plane is not None
    return plane


def test_the_support_plane_measures_the_table_height() -> None:
    plane = _table(np.random.default_rng(0))
    assert abs(plane.d - TABLE) < 1e-3 and plane.normal[2] > 0.999


def test_the_support_plane_is_the_top_even_where_a_side_face_shows_more() -> None:
    """A table seen from a step back: its front face (the same geom, the same label) fills more
    of the image than its top; the support is still the top (a level plane)."""
    rng = np.random.default_rng(1)
    xy = rng.uniform(0.5, 1.0, (800, 2))
    top = np.column_stack([xy, TABLE + rng.normal(0, 0.0015, 800)])
    yz = rng.uniform((0.5, 0.0), (1.0, TABLE), (2400, 2))
    front = np.column_stack([np.full(2400, 0.5) + rng.normal(0, 0.0015, 2400), yz])
    plane = fit_plane(np.vstack([top, front]), 0.005, rng)
    assert plane is not None and plane.normal[2] > 0.999 and abs(plane.d - TABLE) < 2e-3


@pytest.mark.parametrize("yaw", [0.0, 0.4, -1.2])
def test_fits_centre_and_heading_of_a_known_box(yaw: float) -> None:
    rng = np.random.default_rng(1)
    size = (0.12, 0.08, 0.08)
    fit = fit_box(_box_points((1.2, 0.9), yaw, size, rng), _table(rng), size, np.empty((0, 3)))
    assert fit.status is FitStatus.FITTED and fit.pose is not None
    assert np.linalg.norm(fit.pose.t - [1.2, 0.9, TABLE + 0.04]) < 0.004
    dyaw = (fit.pose.yaw - yaw + math.pi / 2) % math.pi - math.pi / 2  # half a turn looks the same
    assert abs(math.degrees(dyaw)) < 1.5
    assert np.linalg.norm(fit.pose.t - [1.2, 0.9, TABLE + 0.04]) > 0.0  # from the points


def test_a_larger_box_is_a_size_mismatch_and_a_raised_one_is_not_resting() -> None:
    rng = np.random.default_rng(2)
    plane = _table(rng)
    big = _box_points((1.2, 0.9), 0.3, (0.2, 0.15, 0.08), rng)
    assert (
        fit_box(big, plane, (0.12, 0.08, 0.08), np.empty((0, 3))).status is FitStatus.SIZE_MISMATCH
    )
    lifted = _box_points((1.2, 0.9), 0.3, (0.12, 0.08, 0.08), rng)
    lifted[:, 2] += 0.1
    assert (
        fit_box(lifted, plane, (0.12, 0.08, 0.08), np.empty((0, 3))).status is FitStatus.NOT_RESTING
    )


def test_a_box_cut_at_one_end_is_put_its_known_length_in_from_the_end_seen_whole() -> None:
    rng = np.random.default_rng(3)
    size = (0.2, 0.1, 0.1)
    p = _box_points((1.0, 1.0), 0.0, size, rng)
    p = p[p[:, 0] < 1.04]  # the +x end hidden behind something from x = 1.04
    hidden = np.array([[1.04, y, TABLE + 0.1] for y in np.linspace(0.96, 1.04, 9)])
    fit = fit_box(p, _table(rng), size, hidden)
    assert fit.ok and fit.truncated[0] and fit.pose is not None
    assert abs(fit.pose.t[0] - 1.0) < 0.005
    unknown = fit_box(p, _table(rng), size, np.empty((0, 3)))
    assert unknown.status is FitStatus.TOO_HIDDEN


def test_a_box_seen_by_its_front_face_only_lies_behind_that_face() -> None:
    """Its top mostly hidden, no sign of what hides it: the part not seen is the one away from
    the camera, so the centre is put half the box in behind the face seen, not before it."""
    rng = np.random.default_rng(4)
    size, yaw, centre = (0.06, 0.06, 0.12), 0.3, (1.2, 0.4)
    u, w = rng.uniform(-0.5, 0.5, 600), rng.uniform(0.0, 1.0, 600)
    front = np.stack([u * size[0], np.full(600, -size[1] / 2), w * size[2]], axis=1)
    strip = np.stack(
        [u * size[0], rng.uniform(-0.5, -0.35, 600) * size[1], np.full(600, size[2])], 1
    )
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    pts = np.vstack([front, strip]) @ rot.T + [*centre, TABLE] + rng.normal(0, 0.0015, (1200, 3))
    eye = np.array([centre[0], centre[1], TABLE]) + rot @ np.array([0.0, -1.2, 0.7])
    fit = fit_box(pts, _table(rng), size, np.empty((0, 3)), eye)
    assert fit.status is FitStatus.FITTED and fit.pose is not None
    assert math.hypot(fit.pose.t[0] - centre[0], fit.pose.t[1] - centre[1]) < 0.005


def test_without_the_camera_a_part_hidden_with_no_sign_of_where_is_too_hidden() -> None:
    rng = np.random.default_rng(5)
    size = (0.2, 0.15, 0.1)
    pts = _box_points((1.2, 0.4), 0.0, size, rng)
    pts = pts[pts[:, 1] < 0.4 - 0.02]  # the +y part not seen
    fit = fit_box(pts, _table(rng), size, np.empty((0, 3)))
    assert fit.status is FitStatus.TOO_HIDDEN
