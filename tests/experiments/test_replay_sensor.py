"""`replay` on recordings from a user's sensor (made here by the analytic renderer): no
camera.json, any ball colour and size, the pose from the floor or the flags, an impact
plane, the ball out of view, depth holes. Scored against the synthetic scene's truth."""

import csv
import json
import math
import shutil

import numpy as np
import pytest
from sensor_recordings import (
    HOLD_FRAMES,
    KINECT,
    REALSENSE,
    REALSENSE_RATE_HZ,
    SensorScene,
    intrinsics_flags,
    write_recording,
)

from optobal.cli import main
from optobal.experiments.replay import replay
from optobal.experiments.replay_settings import ReplayRequest
from perception.synthetic import SyntheticBall

PLANE = "1.6,0,1.0,1,0,0"  # through the bottom of the swing, normal toward the ball (+x)
MEASURED = ("measured-depth", "measured-outline")
DECOY = np.array([2.4, 0.9, 0.9])  # a second ball of the same colour, ~1.5 m from the first


@pytest.fixture(scope="module")
def kinect_scene():
    return SensorScene(depth_holes=((300, 150, 360, 200),), depth_dropout=0.02)


@pytest.fixture(scope="module")
def kinect(tmp_path_factory, kinect_scene):
    """A Kinect recording (525 px, 30 Hz) of a blue 9 cm ball on a 1 m pendulum, a
    textured wall and floor, a depth hole and 2 % depth dropout, no camera.json."""
    return write_recording(tmp_path_factory.mktemp("kinect") / "rec", kinect_scene)


def _errors(report, scene, statuses=MEASURED, beyond_m=0.0):
    """|estimate - true centre| [m] over frames with these statuses and the ball beyond
    beyond_m of the camera, up to the bottom of the swing (the impact)."""
    out = []
    t_hit = scene.pendulum.bottom_time_s if scene.pendulum else math.inf
    for r in report.records:
        truth = scene.trajectory(r.stamp_s)
        if (r.status in statuses and r.stamp_s <= t_hit
                and np.linalg.norm(truth - scene.pose[:3, 3]) > beyond_m):
            out.append(float(np.linalg.norm(r.estimate.position - truth)))
    return np.array(out)


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def test_a_kinect_recording_of_a_blue_ball_without_camera_json_is_tracked_within_a_cm(
    kinect, kinect_scene, capsys
):
    """The issue's case: colour learned, pose from the floor, time to impact printed."""
    args = ["replay", str(kinect), *intrinsics_flags(KINECT), "--ball-colour", "auto",
            "--ball-radius", "0.09", "--camera-pose", "auto", "--impact-plane", PLANE]
    assert main(args) == 0
    out, err = capsys.readouterr()
    assert "ball colour learned" in err and "floor fit" in err
    assert "time to impact" in out and "position RMSE" in out
    report = replay(kinect, request=ReplayRequest(
        fx=KINECT.fx, fy=KINECT.fy, cx=KINECT.cx, cy=KINECT.cy, ball_radius="0.09",
        ball_colour="auto", camera_pose="auto", impact_plane=PLANE))
    measured = _errors(report, kinect_scene)
    far = _errors(report, kinect_scene, statuses=(*MEASURED, "predicted"), beyond_m=0.5)
    assert len(measured) >= 8 and _rms(measured) <= 0.01
    assert len(far) >= len(measured) and _rms(far) <= 0.02
    # the last prediction before the impact lands within 30 ms of the true bottom
    last = [r for r in report.records if r.time_to_impact_s > 0.0][-1]  # NaN: False
    assert last.stamp_s + last.time_to_impact_s == pytest.approx(
        kinect_scene.pendulum.bottom_time_s, abs=0.03)
    # the report's own split agrees with the truth (groundtruth.txt is the same truth)
    assert report.position_rmse_measured_m == pytest.approx(_rms(measured), rel=0.05)


def test_a_realsense_recording_at_60_hz_with_a_tripod_pose_and_the_pendulum_filter(tmp_path):
    scene = SensorScene(intrinsics=REALSENSE, rate_hz=REALSENSE_RATE_HZ, height_m=1.1,
                        pitch_deg=10.0, ball_rgb=(40, 170, 60), radius_m=0.1)
    rec = write_recording(tmp_path / "rs", scene)
    report = replay(rec, estimator="pendulum", background_frames=HOLD_FRAMES, request=(
        ReplayRequest(fx=REALSENSE.fx, fy=REALSENSE.fy, cx=REALSENSE.cx, cy=REALSENSE.cy,
                      ball_radius=0.1, ball_colour="green", camera_height=1.1,
                      camera_pitch=10.0, rod_length=1.0, impact_plane=PLANE)))
    measured = _errors(report, scene)
    assert report.predictor == "tracked pendulum"
    assert len(measured) >= 20 and _rms(measured) <= 0.01


def _thrown(t0, start=(2.0, -0.6, 0.9), v0=(0.0, 1.2, 5.11)):
    start, v0 = np.array(start), np.array(v0)

    def position(t):
        dt = max(t - t0, 0.0)
        return start + v0 * dt + np.array([0.0, 0.0, -0.5 * 9.81 * dt * dt])

    return position


def _out_of_view(scene, t) -> bool:
    """Whether the whole ball is outside the image (from the truth and the intrinsics)."""
    c = scene.pose[:3, :3].T @ (scene.trajectory(t) - scene.pose[:3, 3])
    k = scene.intrinsics
    top_v = k.fy * (c[1] + scene.radius_m) / c[2] + k.cy  # lowest image point of the ball
    return top_v < 0.0


def test_a_ball_out_of_view_is_predicted_with_growing_sigma_and_a_far_blob_is_gated_out(
    tmp_path,
):
    t0 = HOLD_FRAMES / 30.0
    thrown = _thrown(t0)
    scene = SensorScene(pitch_deg=0.0, ball_rgb=(200, 40, 170), trajectory=thrown,
                        duration_s=t0 + 0.85)
    gap = [t for t in np.arange(int(scene.duration_s * 30) + 1) / 30.0 if _out_of_view(scene, t)]
    assert 4 <= len(gap) <= 8  # the scene: out of view for a few frames
    # a second magenta ball shows up far away for two frames while the ball is away
    decoy = SyntheticBall(lambda t: DECOY if gap[1] - 1e-6 <= t <= gap[2] + 1e-6 else None,
                          0.09, (200, 40, 170))
    scene.distractors = (decoy,)
    rec = write_recording(tmp_path / "thrown", scene)
    csv_path = tmp_path / "traj.csv"
    code = main(["replay", str(rec), *intrinsics_flags(KINECT), "--ball-colour", "magenta",
                 "--ball-radius", "0.09", "--camera-height", "1.2", "--csv", str(csv_path)])
    assert code == 0
    rows = list(csv.DictReader(csv_path.open()))
    by_t = {round(float(r["stamp_s"]), 4): r for r in rows}
    gap_rows = [by_t[round(t, 4)] for t in gap]
    assert all(r["status"] == "predicted" for r in gap_rows)
    sigmas = [float(r["position_sigma_m"]) for r in gap_rows]
    assert all(b > a for a, b in zip(sigmas, sigmas[1:], strict=False))
    decoy_rows = [r for r in gap_rows if decoy.position(float(r["stamp_s"])) is not None]
    assert len(decoy_rows) == 2 and all(r["detected"] == "1" for r in decoy_rows)  # seen,
    for r in gap_rows:  # but gated out: it never pulled the estimate toward it
        p = np.array([float(r[k]) for k in ("x_m", "y_m", "z_m")])
        assert np.linalg.norm(p - DECOY) > 0.5
    after = [r for r in rows if float(r["stamp_s"]) > gap[-1]]
    assert any(r["status"] in MEASURED for r in after)  # re-acquired on re-entry
    report = replay(rec, request=ReplayRequest(
        fx=KINECT.fx, fy=KINECT.fy, cx=KINECT.cx, cy=KINECT.cy, ball_radius=0.09,
        ball_colour="magenta", camera_height=1.2))
    measured = _errors(report, scene)
    predicted = _errors(report, scene, statuses=("predicted",))
    assert _rms(measured) <= 0.01 and len(predicted) >= len(gap)
    assert report.position_rmse_predicted_m == pytest.approx(_rms(predicted), rel=0.05)
    assert report.position_rmse_measured_m == pytest.approx(_rms(measured), rel=0.05)


def test_a_tilted_camera_given_as_a_quaternion_tracks_the_ball(tmp_path):
    scene = SensorScene(pitch_deg=25.0, height_m=1.5, ball_rgb=(230, 210, 30))
    rec = write_recording(tmp_path / "tilted", scene)
    r = scene.pose[:3, :3]
    w = math.sqrt(1.0 + np.trace(r)) / 2.0
    q = ((r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w),
         (r[1, 0] - r[0, 1]) / (4 * w), w)
    pose = ",".join(f"{v:.9f}" for v in (*scene.pose[:3, 3], *q))
    report = replay(rec, request=ReplayRequest(
        fx=KINECT.fx, fy=KINECT.fy, cx=KINECT.cx, cy=KINECT.cy, ball_radius=0.09,
        ball_colour="#e6d21e", camera_pose=pose))
    assert _rms(_errors(report, scene)) <= 0.01


def test_camera_json_fields_are_honoured_and_flags_override_them(kinect, kinect_scene, tmp_path):
    rec = tmp_path / "withjson"
    shutil.copytree(kinect, rec)
    assert main(["replay-template", str(rec)]) == 0
    assert main(["replay-template", str(rec)]) == 2  # no overwrite without --force
    meta = json.loads((rec / "camera.json").read_text())
    meta.update(ball_radius_m=0.09, ball_colour="blue", camera_pose=None, camera_height_m=1.2,
                camera_pitch_deg=15.0, impact_plane={"point": [1.6, 0, 1.0],
                                                     "normal": [1, 0, 0], "frame": "world"})
    (rec / "camera.json").write_text(json.dumps(meta))
    report = replay(rec)
    assert report.impact_plane and _rms(_errors(report, kinect_scene)) <= 0.01
    # a flag wins over camera.json: a radius of 0.3 m finds no ball of that size
    wrong = replay(rec, request=ReplayRequest(ball_radius=0.3))
    assert wrong.measured < report.measured


def _request(**kw) -> ReplayRequest:
    return ReplayRequest(fx=KINECT.fx, fy=KINECT.fy, cx=KINECT.cx, cy=KINECT.cy,
                         ball_radius=0.09, ball_colour="blue", camera_height=1.2,
                         camera_pitch=15.0, **kw)


def test_an_impact_plane_in_the_camera_frame_is_the_same_plane_in_the_world(
    kinect, kinect_scene
):
    pose = kinect_scene.pose  # world = camera pose * camera
    point = pose[:3, :3].T @ (np.array([1.6, 0.0, 1.0]) - pose[:3, 3])
    normal = pose[:3, :3].T @ np.array([1.0, 0.0, 0.0])
    camera_plane = ",".join(f"{v:.9f}" for v in (*point, *normal))
    world = replay(kinect, request=_request(impact_plane=PLANE))
    camera = replay(kinect, request=_request(impact_plane=camera_plane,
                                             impact_plane_frame="camera"))
    a = [r.time_to_impact_s for r in world.records]
    b = [r.time_to_impact_s for r in camera.records]
    assert np.sum(np.isfinite(a)) >= 5
    assert np.allclose(a, b, atol=1e-6, equal_nan=True)


def test_without_ground_truth_the_checkable_figures_are_printed_and_the_csv_written(
    kinect, kinect_scene, tmp_path, capsys
):
    bare = tmp_path / "nogt"
    shutil.copytree(kinect, bare)
    (bare / "groundtruth.txt").unlink()
    table = tmp_path / "nogt.csv"
    args = ["replay", str(bare), *intrinsics_flags(KINECT), "--ball-colour", "blue",
            "--ball-radius", "0.09", "--camera-height", "1.2", "--camera-pitch", "15",
            "--csv", str(table), "--print-frames"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "accuracy: n/a (no groundtruth.txt)" in out
    assert "detections per second" in out and "residual" in out and "latency" in out
    assert "measured-depth" in out and "predicted" in out  # per-frame lines
    rows = list(csv.DictReader(table.open()))
    assert len(rows) == len(kinect_scene.source().stamps_s) - HOLD_FRAMES
    for r in rows:  # the written trajectory is the ball's (checked against the truth)
        if r["status"] in MEASURED:
            p = np.array([float(r[k]) for k in ("x_m", "y_m", "z_m")])
            assert np.linalg.norm(p - kinect_scene.trajectory(float(r["stamp_s"]))) < 0.02
