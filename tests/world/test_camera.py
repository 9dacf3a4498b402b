"""The off-screen RGB-D camera: projection, metric depth, valid range, one render pass."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from optobal.sim.camera import CameraNoise, RGBDCamera
from optobal.sim.scene import PendulumConfig, build_pendulum_model
from perception.frame import DEPTH_MAX_M, DEPTH_MIN_M

# A camera at the origin looking along +x (world), a red marker sphere off-axis and a
# fronto-parallel wall; tiny and fast, but rendered by the same code as the robot's camera.
XML = """
<mujoco>
  <statistic extent="4" center="1 0 0"/>
  <visual><global offwidth="640" offheight="480"/><map znear="0.005" zfar="2"/></visual>
  <asset><material name="glow" rgba="1 0 0 1" emission="1"/></asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" castshadow="false"/>
    <camera name="cam" pos="0 0 1" xyaxes="0 -1 0 0 0 1" fovy="45" resolution="640 480"/>
    <geom name="wall" type="box" size="0.01 3 3" pos="{wall} 0 1" rgba="0.2 0.3 0.8 1"/>
    <geom name="marker" type="sphere" size="0.02" pos="{mx} {my} {mz}" material="glow"/>
  </worldbody>
</mujoco>
"""


def _camera(wall=2.0, marker=(-1.0, 0.0, 1.0), noise=None):
    """Marker default: behind the camera, out of view."""
    model = mujoco.MjModel.from_xml_string(
        XML.format(wall=wall, mx=marker[0], my=marker[1], mz=marker[2])
    )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    rng = np.random.default_rng(0) if noise else None
    return RGBDCamera(model, "cam", noise=noise, rng=rng), data


def test_a_known_world_point_projects_to_the_right_pixel():
    marker = np.array([1.5, 0.3, 1.2])
    cam, data = _camera(marker=tuple(marker))
    frame = cam.render(data)
    red = (frame.rgb[:, :, 0] > 150) & (frame.rgb[:, :, 2] < 100)
    v, u = np.nonzero(red)
    assert u.size > 20
    observed = np.array([u.mean() + 0.5, v.mean() + 0.5])  # pixel centres at +0.5
    world_to_cam = np.linalg.inv(frame.camera_to_world)
    p = world_to_cam[:3, :3] @ marker + world_to_cam[:3, 3]
    k = frame.intrinsics
    expected = np.array([k.fx * p[0] / p[2] + k.cx, k.fy * p[1] / p[2] + k.cy])
    # the sphere's silhouette centre sits within a fraction of a pixel of its centre's image
    assert np.linalg.norm(observed - expected) < 0.6
    cam.close()


def test_depth_equals_distance_along_the_optical_axis_within_1_mm():
    cam, data = _camera(wall=2.0)
    frame = cam.render(data)
    wall_face = 2.0 - 0.01
    mask = frame.depth > 0
    # a fronto-parallel wall has the same z-depth everywhere (not the ray length)
    assert np.abs(frame.depth[mask] - wall_face).max() < 1e-3
    assert frame.depth[240, 320] == pytest.approx(wall_face, abs=1e-3)
    cam.close()


def test_depth_outside_the_sensor_range_reads_zero():
    cam, data = _camera(wall=DEPTH_MAX_M + 0.5, marker=(0.3, 0.0, 1.0))
    frame = cam.render(data)
    assert frame.depth[0, 0] == 0.0  # the wall is beyond 3.5 m
    assert frame.depth[240, 320] == 0.0  # the marker is nearer than 0.4 m
    valid = frame.depth[frame.depth > 0]
    assert valid.size == 0 or (valid.min() >= DEPTH_MIN_M and valid.max() <= DEPTH_MAX_M)
    cam.close()


def test_single_pass_and_two_pass_rendering_give_the_same_images():
    cam, data = _camera()
    one = cam.render(data)
    two = cam.render(data, single_pass=False)
    np.testing.assert_array_equal(one.rgb, two.rgb)
    np.testing.assert_array_equal(one.depth, two.depth)
    cam.close()


def test_depth_noise_follows_the_sensor_model_and_is_seeded():
    cam, data = _camera(wall=2.0, noise=CameraNoise(depth=True, rgb_sigma=0.0))
    frame = cam.render(data)
    valid = frame.depth[frame.depth > 0]
    sigma = 0.0012 + 0.0019 * (1.99 - 0.4) ** 2
    assert np.std(valid) == pytest.approx(sigma, rel=0.1)
    cam.close()
    cam2, data2 = _camera(wall=2.0, noise=CameraNoise(depth=True, rgb_sigma=0.0))
    np.testing.assert_array_equal(cam2.render(data2).depth, frame.depth)
    cam2.close()


def test_the_head_camera_sees_the_held_ball():
    model, geometry = build_pendulum_model(PendulumConfig(0.13))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("centred").id)
    data.qpos[model.joint("pendulum_hinge").qposadr[0]] = geometry.release_angle_rad
    mujoco.mj_forward(model, data)
    cam = RGBDCamera(model, "head_rgbd")
    frame = cam.render(data)
    orange = (frame.rgb[:, :, 0] > 180) & (frame.rgb[:, :, 1] < 140) & (frame.rgb[:, :, 2] < 80)
    assert orange.sum() > 500
    ball = data.site("ball_center").xpos
    world_to_cam = np.linalg.inv(frame.camera_to_world)
    p = world_to_cam[:3, :3] @ ball + world_to_cam[:3, 3]
    v, u = np.nonzero(orange)
    k = frame.intrinsics
    assert abs(u.mean() + 0.5 - (k.fx * p[0] / p[2] + k.cx)) < 3
    cam.close()
