"""The ball's colour from a user (names, RGB, hex, HSV ranges) or learned from the frames,
and the camera's pose from the floor: checked against the synthetic scene's truth."""

import math

import cv2
import numpy as np
import pytest

from perception.camera_pose import FloorNotFound, fit_floor, pose_from_tum, tripod_pose
from perception.colour import ColourLearningError, learn_ball_colour, parse_ball_colour
from perception.detector import BallDetector, DetectorConfig
from perception.frame import Intrinsics
from perception.geometry import project_world_points
from perception.synthetic import SceneConfig, SyntheticBall, SyntheticFrameSource, look_at

SMALL = Intrinsics(262.5, 262.5, 159.5, 119.5, 320, 240)  # a Kinect at half resolution
EYE = np.array([0.0, 0.0, 1.2])


def _camera(pitch_deg: float = 15.0, roll_deg: float = 0.0) -> np.ndarray:
    p, r = math.radians(pitch_deg), math.radians(roll_deg)
    forward = np.array([math.cos(p), 0.0, -math.sin(p)])
    up = np.array([math.sin(p) * math.cos(r), math.sin(r), math.cos(p) * math.cos(r)])
    return look_at(EYE, EYE + forward, up)


def _moving_ball(rgb, t0=0.25):
    start = np.array([2.2, -0.5, 1.0])
    return lambda t: start + np.array([-0.4, 1.2, 0.3]) * max(t - t0, 0.0)


def _frames(rgb, n=16, pose=None, seed=0):
    src = SyntheticFrameSource(np.arange(n) / 30.0, SyntheticBall(_moving_ball(rgb), 0.09, rgb),
                               _camera() if pose is None else pose,
                               SceneConfig(intrinsics=SMALL, seed=seed))
    return src, list(src.frames())


def _hue(rgb) -> int:
    return int(cv2.cvtColor(np.array([[rgb]], np.uint8), cv2.COLOR_RGB2HSV)[0, 0, 0])


def _in_band(band, hue: int) -> bool:
    lo, hi = band.hsv_lower[0], band.hsv_upper[0]
    return lo <= hue <= hi if lo <= hi else (hue >= lo or hue <= hi)


@pytest.mark.parametrize("text, rgb", [
    ("blue", (30, 70, 200)), ("#1e46c8", (30, 70, 200)), ("40,170,60", (40, 170, 60)),
    ("red", (210, 30, 30)), ("yellow", (230, 210, 30)), ("MAGENTA", (200, 40, 170)),
])
def test_a_named_rgb_or_hex_colour_gives_a_band_around_its_hue(text, rgb):
    band = parse_ball_colour(text)
    assert _in_band(band, _hue(rgb))
    assert not _in_band(band, (_hue(rgb) + 90) % 180)  # the opposite hue is outside


def test_orange_is_the_default_band_and_an_hsv_range_is_taken_as_given():
    d = DetectorConfig()
    assert parse_ball_colour("orange").hsv_lower == d.hsv_lower
    band = parse_ball_colour("hsv:100,120,50-130,255,255")
    assert (band.hsv_lower, band.hsv_upper) == ((100, 120, 50), (130, 255, 255))


@pytest.mark.parametrize("text", ["beige", "#12345", "hsv:1,2,3", "300,0,0", "128,128,128",
                                  "hsv:10,300,0-20,255,255"])
def test_a_bad_colour_is_refused_naming_the_flag(text):
    with pytest.raises(ValueError, match="--ball-colour"):
        parse_ball_colour(text)


@pytest.mark.parametrize("rgb", [(30, 70, 200), (210, 30, 30), (40, 170, 60), (230, 210, 30),
                                 (200, 40, 170)])
def test_the_learned_band_holds_the_balls_hue_and_the_detector_then_finds_it(rgb):
    """Blue, red (hue band wrapping through 0), green, yellow and magenta balls over the
    textured blue-grey wall and grey floor."""
    src, frames = _frames(rgb)
    learned = learn_ball_colour(frames[:6], frames[6:], 0.09)
    assert _in_band(learned.band, _hue(rgb))
    assert learned.background_fraction < 0.01
    det = BallDetector(DetectorConfig(hsv_lower=learned.band.hsv_lower,
                                      hsv_upper=learned.band.hsv_upper))
    det.learn_background(frames[:6])
    for frame in frames[10:]:
        found = det.detect(frame)
        true_px = project_world_points(frame.intrinsics, frame.camera_to_world,
                                       src.ball_position(frame.stamp_s)[None])[0]
        assert found is not None and np.linalg.norm(found.centroid_px - true_px) < 2.0


def test_colour_learning_refuses_a_ball_of_the_wrong_size():
    _, frames = _frames((30, 70, 200))
    with pytest.raises(ColourLearningError, match="--ball-radius"):
        learn_ball_colour(frames[:6], frames[6:], 0.3)


@pytest.mark.parametrize("pitch, roll", [(15.0, 0.0), (35.0, 0.0), (5.0, 12.0), (25.0, -8.0)])
def test_the_floor_fit_finds_gravity_and_the_camera_height(pitch, roll):
    pose = _camera(pitch, roll)
    src = SyntheticFrameSource([0.0, 1 / 30, 2 / 30], None, pose, SceneConfig(intrinsics=SMALL))
    fit = fit_floor(list(src.frames()))
    true_up = pose[:3, :3].T @ np.array([0.0, 0.0, 1.0])  # world up in the camera frame
    assert math.degrees(math.acos(min(1.0, fit.up_camera @ true_up))) < 0.5
    assert fit.height_m == pytest.approx(EYE[2], abs=0.01)
    # the floor frame's z is the world's z; its origin is below the camera
    est = fit.camera_to_world
    assert np.allclose(est[:3, :3].T @ [0, 0, 1], true_up, atol=0.01)
    if roll == 0.0:  # no roll: the floor frame is the scene's world frame
        assert np.allclose(est, pose, atol=0.01)


def test_without_a_floor_in_view_the_fit_stops_instead_of_guessing_an_axis():
    up_pose = _camera(-20.0)  # looking up at the wall: no floor in the image
    src = SyntheticFrameSource([0.0], None, up_pose, SceneConfig(intrinsics=SMALL))
    with pytest.raises(FloorNotFound, match="no floor"):
        fit_floor(list(src.frames()))


def test_tripod_and_quaternion_poses_are_the_cameras_pose():
    for pitch in (0.0, 15.0, -10.0):
        assert np.allclose(tripod_pose(1.2, pitch), _camera(pitch), atol=1e-12)
    pose = _camera(25.0, 10.0)
    q = _quaternion(pose[:3, :3])
    assert np.allclose(pose_from_tum([*pose[:3, 3], *q]), pose, atol=1e-9)
    with pytest.raises(ValueError, match="norm"):
        pose_from_tum([0, 0, 1, 0, 0, 0, 2])


def _quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(qx, qy, qz, qw) of a rotation matrix (trace > 0 here), written out independently."""
    w = math.sqrt(1.0 + np.trace(r)) / 2.0
    return ((r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w),
            (r[1, 0] - r[0, 1]) / (4 * w), w)
