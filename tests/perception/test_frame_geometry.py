import math

import numpy as np
import pytest
from perception_scenes import SMALL, camera_pose

from perception.frame import Frame, Intrinsics, depth_sigma_m
from perception.geometry import (
    MeasurementConfig,
    backproject,
    ball_measurement,
    camera_points_to_pixels,
    pixel_rays,
    project_world_points,
    robust_depth,
    transform_points,
)
from perception.synthetic import SyntheticBall, SyntheticFrameSource, look_at


def test_from_fov_uses_mujoco_focal_length_and_image_centre():
    intr = Intrinsics.from_fov(640, 480, 45.0)
    assert intr.fx == pytest.approx(0.5 * 480 / math.tan(math.radians(22.5)))
    assert intr.fy == intr.fx
    assert (intr.cx, intr.cy) == (320.0, 240.0)


def test_optical_axis_hits_the_corner_between_the_four_centre_pixels():
    uv, z = camera_points_to_pixels(SMALL, np.array([[0.0, 0.0, 2.0]]))
    assert np.allclose(uv[0], [SMALL.width / 2, SMALL.height / 2])
    # pixel index (159, 119) has its centre at (159.5, 119.5): half a pixel off the axis
    ray = pixel_rays(SMALL, np.array([159.5, 119.5]))
    assert ray[0] == pytest.approx(-0.5 / SMALL.fx)
    assert ray[1] == pytest.approx(-0.5 / SMALL.fy)


def test_projection_and_back_projection_round_trip():
    rng = np.random.default_rng(0)
    uv = rng.uniform([0, 0], [SMALL.width, SMALL.height], size=(50, 2))
    z = rng.uniform(0.4, 3.5, size=50)
    uv2, z2 = camera_points_to_pixels(SMALL, backproject(SMALL, uv, z))
    assert np.allclose(uv2, uv) and np.allclose(z2, z)
    pose = camera_pose()
    world = transform_points(pose, backproject(SMALL, uv, z))
    uv3, z3 = project_world_points(SMALL, pose, world)
    assert np.allclose(uv3, uv) and np.allclose(z3, z)


def test_depth_noise_model_is_nguyen_2012():
    assert depth_sigma_m(0.4) == pytest.approx(0.0012)
    assert depth_sigma_m(2.4) == pytest.approx(0.0012 + 0.0019 * 4.0)


def test_frame_validation_names_the_field():
    ok = dict(rgb=np.zeros((240, 320, 3), np.uint8), depth=np.zeros((240, 320), np.float32),
              stamp_s=0.0, intrinsics=SMALL, camera_to_world=np.eye(4))
    Frame(**ok)
    for field, bad in [("rgb", np.zeros((240, 320), np.uint8)),
                       ("depth", np.zeros((240, 320), np.float64)),
                       ("camera_to_world", np.diag([1.0, 1.0, -1.0, 1.0])),
                       ("stamp_s", float("nan"))]:
        with pytest.raises(ValueError, match=field):
            Frame(**{**ok, field: bad})
    with pytest.raises(ValueError, match="fx"):
        Intrinsics(fx=-1.0, fy=1.0, cx=0.0, cy=0.0, width=4, height=4)


def test_synthetic_sphere_depth_lies_exactly_on_the_sphere(quiet_scene):
    centre = np.array([1.2, 0.1, 0.7])
    src = SyntheticFrameSource([0.0], SyntheticBall(lambda t: centre, radius_m=0.1),
                               camera_pose(), quiet_scene)
    frame = next(src.frames())
    ball = np.all(frame.rgb == frame.rgb[tuple(np.array(
        project_world_points(SMALL, frame.camera_to_world, centre[None])[0][0][::-1], int))],
        axis=2) | (np.abs(frame.depth - 1.1) < 0.15)
    rows, cols = np.nonzero(ball & (frame.depth > 0))
    uv = np.stack([cols + 0.5, rows + 0.5], axis=1)
    pts = transform_points(frame.camera_to_world, backproject(SMALL, uv, frame.depth[rows, cols]))
    dist = np.linalg.norm(pts - centre, axis=1)
    on_ball = dist < 0.2
    assert on_ball.sum() > 500
    assert np.allclose(dist[on_ball], 0.1, atol=2e-6)
    # the nearest surface point is at range |c - eye| - r
    eye = frame.camera_to_world[:3, 3]
    rng = np.linalg.norm(pts[on_ball] - eye, axis=1)
    assert rng.min() == pytest.approx(np.linalg.norm(centre - eye) - 0.1, abs=2e-3)


def test_synthetic_depth_is_zero_outside_the_valid_range(quiet_scene):
    src = SyntheticFrameSource([0.0], SyntheticBall(lambda t: np.array([0.3, 0.0, 0.8]),
                                                    radius_m=0.05), camera_pose(), quiet_scene)
    frame = next(src.frames())
    d = frame.depth
    assert np.all((d == 0.0) | ((d >= 0.4) & (d <= 3.5)))
    u, _ = project_world_points(SMALL, frame.camera_to_world, np.array([[0.3, 0.0, 0.8]]))
    col, row = int(u[0, 0]), int(u[0, 1])
    assert d[row, col] == 0.0  # ball at 0.3 m: inside the minimum range


def test_median_depth_grows_its_window_over_a_hole_and_ignores_non_finite():
    depth = np.full((60, 60), 1.5, np.float32)
    depth[25:36, 25:36] = 0.0  # 11x11 hole: the 5x5 window finds nothing
    depth[28:33, 10:50] = np.nan
    depth[10:15, 10:50] = np.inf
    found = robust_depth(depth, np.array([30.5, 30.5]))
    assert found is not None and found[0] == pytest.approx(1.5)
    depth[:] = 0.0
    assert robust_depth(depth, np.array([30.5, 30.5])) is None


def test_ball_measurement_without_noise_is_within_two_millimetres(quiet_scene):
    from perception.detector import BallDetector

    for centre in ([1.0, 0.0, 0.75], [1.4, 0.35, 0.55], [0.8, -0.2, 0.72]):
        c = np.array(centre)
        src = SyntheticFrameSource([0.0, 0.04], SyntheticBall(lambda t, c=c: c if t > 0 else None),
                                   camera_pose(), quiet_scene)
        frames = list(src.frames())
        det = BallDetector()
        det.learn_background(frames[:1])
        d = det.detect(frames[1])
        assert d is not None
        uv_true, _ = project_world_points(SMALL, frames[1].camera_to_world, c[None])
        assert np.linalg.norm(d.centroid_px - uv_true[0]) < 1.5  # perspective offset included
        m = ball_measurement(frames[1], d.centroid_px, MeasurementConfig(ball_radius_m=0.1),
                             d.mask)
        assert m is not None
        assert np.linalg.norm(m.position_world - c) < 0.002
        # the viewing ray is a principal axis of the covariance, with the depth-model variance
        ray = m.position_world - frames[1].camera_to_world[:3, 3]
        ray /= np.linalg.norm(ray)
        along = m.covariance_world @ ray
        assert np.allclose(along, (ray @ along) * ray, atol=1e-12)
        sigma_z = depth_sigma_m(m.surface_depth_m) * 1.2533 / np.sqrt(m.n_depth_pixels)
        assert np.sqrt(ray @ along) >= sigma_z * 0.999


def test_perspective_correction_moves_the_centre_ray_toward_the_principal_point(quiet_scene):
    c = np.array([0.8, 0.35, 0.6])  # far off-axis, close: large perspective offset
    src = SyntheticFrameSource([0.0, 0.04], SyntheticBall(lambda t: c if t > 0 else None),
                               look_at((0, 0, 0.9), (1, 0, 0.75)), quiet_scene)
    from perception.detector import BallDetector

    frames = list(src.frames())
    det = BallDetector()
    det.learn_background(frames[:1])
    d = det.detect(frames[1])
    with_corr = ball_measurement(frames[1], d.centroid_px, MeasurementConfig(), d.mask)
    without = ball_measurement(frames[1], d.centroid_px,
                               MeasurementConfig(perspective_correction=False), d.mask)
    err_with = np.linalg.norm(with_corr.position_world - c)
    err_without = np.linalg.norm(without.position_world - c)
    assert err_with < 0.5 * err_without
