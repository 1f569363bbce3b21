"""The depth camera model: pinhole back-projection, noise growing with distance squared,
dropouts at grazing angles."""

from __future__ import annotations

import numpy as np

from robots.profiles import KINECT, DepthSensor
from robots.sim.sensing.depth import DepthImage, Intrinsics, add_noise, grazing_angles

K = Intrinsics.of(44.3, 640, 480)


def test_back_projected_pixels_project_back_to_their_centres() -> None:
    depth = np.full((480, 640), 1.3)
    img = DepthImage(0, depth, np.zeros((480, 640), np.int32), K, np.eye(3), np.zeros(3))
    p = img.camera_points()
    uv = K.project(p.reshape(-1, 3)).reshape(480, 640, 2)
    assert np.allclose(uv[10, 20], (20.5, 10.5))
    assert np.allclose(p[..., 2], -1.3)  # MuJoCo cameras look along -z


def test_noise_grows_with_the_square_of_the_distance() -> None:
    rng = np.random.default_rng(0)
    quiet = DepthSensor(grazing_start=89.0, grazing_end=90.0)
    near = add_noise(np.full((480, 640), 1.0), K, quiet, rng) - 1.0
    far = add_noise(np.full((480, 640), 2.0), K, quiet, rng) - 2.0
    assert abs(np.nanstd(near) - KINECT.sigma_k * 1.0) < 1e-4
    assert 3.8 < np.nanstd(far) / np.nanstd(near) < 4.2


def test_a_surface_seen_at_a_grazing_angle_drops_out_a_frontal_one_does_not() -> None:
    rng = np.random.default_rng(1)
    frontal = np.full((480, 640), 1.5)
    rows = np.arange(480)[:, None] * np.ones((1, 640))
    steep = 1.0 + rows * 0.05  # depth jumps 5 cm a row: a floor seen almost edge-on
    assert np.degrees(np.median(grazing_angles(frontal, K))) < 25
    assert np.degrees(np.median(grazing_angles(steep[:100], K))) > 80
    assert np.isnan(add_noise(frontal, K, KINECT, rng)).mean() < 0.01
    assert np.isnan(add_noise(steep[:100], K, KINECT, rng)).mean() > 0.9


def test_depths_outside_the_range_are_dropped() -> None:
    out = add_noise(np.array([[0.2, 1.0, 6.0]] * 3), K, KINECT, np.random.default_rng(2))
    assert np.isnan(out[1, 0]) and np.isnan(out[1, 2])


def test_grazing_angle_is_between_the_ray_and_the_normal_of_the_neighbour_steps() -> None:
    rng = np.random.default_rng(3)
    depth = 1.0 + 0.3 * rng.random((6, 8))
    img = DepthImage(0, depth, np.zeros((6, 8), np.int32), K, np.eye(3), np.zeros(3))
    p = img.camera_points()
    angles = grazing_angles(depth, K)
    for v, u in [(0, 0), (2, 5), (4, 6)]:
        n = np.cross(p[v, u + 1] - p[v, u], p[v + 1, u] - p[v, u])
        ray = p[v, u]
        cos = abs(n @ ray) / (np.linalg.norm(n) * np.linalg.norm(ray))
        assert abs(angles[v, u] - np.arccos(cos)) < 1e-4
    assert np.allclose(angles[-1, :], np.pi / 2) and np.allclose(angles[:, -1], np.pi / 2)
