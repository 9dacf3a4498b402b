"""Measurement biases found on rendered frames, reproduced on synthetic ones."""

import dataclasses

import numpy as np
import pytest
from perception_scenes import camera_pose

from perception.detector import BallDetector, DetectorConfig
from perception.geometry import MeasurementConfig, project_world_points, silhouette_measurement
from perception.synthetic import SyntheticBall, SyntheticFrameSource

BALL_AT = np.array([0.8, 0.0, 0.62])


def frames_with_a_rod(scene, rod_width_px=6):
    """A background frame and a frame whose ball is notched at the top by a dark rod (as the
    pendulum's rod notches the rendered ball), and the true centre's pixel."""
    stamps = np.array([0.0, 0.04, 0.08])
    ball = SyntheticBall(lambda t: BALL_AT if t > 0.05 else None)
    frames = list(SyntheticFrameSource(stamps, ball, camera_pose(), scene).frames())
    last = frames[-1]
    uv, _ = project_world_points(last.intrinsics, last.camera_to_world, BALL_AT[None])
    u, v = int(uv[0, 0]), int(uv[0, 1])
    rgb = last.rgb.copy()
    rgb[: v - 10, u - rod_width_px // 2 : u + rod_width_px // 2] = (40, 40, 40)
    return frames[:2], dataclasses.replace(last, rgb=rgb), uv[0]


@pytest.mark.parametrize("hull", [True, False])
def test_the_convex_hull_removes_the_rods_notch_from_centroid_and_outline(quiet_scene, hull):
    background, frame, true_uv = frames_with_a_rod(quiet_scene)
    detector = BallDetector(DetectorConfig(convex_hull=hull))
    detector.learn_background(background)
    det = detector.detect(frame)
    centroid_error_px = det.centroid_px[1] - true_uv[1]
    sil = silhouette_measurement(frame, det.mask, MeasurementConfig(),
                                 hull_tolerance_px=1.0 if hull else None)
    cam = frame.camera_to_world[:3, 3]
    range_error = np.linalg.norm(sil.position_world - cam) / np.linalg.norm(BALL_AT - cam) - 1
    if hull:
        assert abs(centroid_error_px) < 0.3
        assert abs(range_error) < 0.002
    else:  # the notch pushes the centroid down and shrinks the outline (a farther ball)
        assert centroid_error_px > 0.4
        assert range_error > 0.02



def test_outline_measurements_are_scaled_by_the_depth_calibration(quiet_scene, monkeypatch):
    import perception.pipeline as pipeline_module
    from perception.pipeline import PerceptionPipeline, PipelineConfig

    real = pipeline_module.silhouette_measurement

    def biased(frame, mask, config, **kw):  # the outline reads 1 % too far along the ray
        m = real(frame, mask, config, **kw)
        cam = frame.camera_to_world[:3, 3]
        return dataclasses.replace(m, position_world=cam + 1.01 * (m.position_world - cam))

    monkeypatch.setattr(pipeline_module, "silhouette_measurement", biased)
    stamps = np.arange(0.0, 0.4, 0.04)
    ball = SyntheticBall(lambda t: BALL_AT + [-0.1 * t, 0.0, 0.0] if t > 0.05 else None)
    frames = list(SyntheticFrameSource(stamps, ball, camera_pose(), quiet_scene).frames())
    for calibrate, tolerance in ((True, 0.002), (False, None)):
        pipe = PerceptionPipeline(PipelineConfig(calibrate_outline=calibrate))
        pipe.learn_background(frames[:2])
        for f in frames[2:]:
            pipe.process(f)
        last = frames[-1]
        det = pipe.detector.detect(last)
        outline = pipe._silhouette(last, det)
        cam = last.camera_to_world[:3, 3]
        truth = np.linalg.norm(ball.position(last.stamp_s) - cam)
        error = np.linalg.norm(outline.position_world - cam) / truth - 1
        if calibrate:
            assert pipe.outline_range_scale == pytest.approx(1 / 1.01, abs=0.002)
            assert abs(error) < tolerance
            # the calibration stops after its frames, and a reset starts it again
            assert pipe.outline_calibrations == pipe.config.outline_calibration_frames
            pipe.reset()
            assert pipe.outline_calibrations == 0 and pipe.outline_range_scale is None
        else:
            assert pipe.outline_range_scale is None
            assert pipe.outline_calibrations == 0
            assert error > 0.008
