import dataclasses

import numpy as np
import pytest
from perception_scenes import camera_pose, linear_path

from perception.detector import DetectorConfig, DetectorMode
from perception.frame import Frame
from perception.pendulum import PendulumTrackerConfig
from perception.pipeline import PerceptionPipeline, PipelineConfig
from perception.synthetic import SyntheticBall, SyntheticFrameSource, look_at
from perception.tracker import TrackerConfig

DT = 0.04
STAMPS = np.arange(0.0, 1.2, DT)
LEARN = 6  # frames before the ball appears
APPROACH = linear_path([2.0, 0.1, 0.75], [-1.2, 0.0, -0.05], t0=LEARN * DT)


def ball_after(path, t0=LEARN * DT, **kw):
    return SyntheticBall(lambda t: path(t) if t >= t0 else None, **kw)


def run(frames, pipeline=None, learn=LEARN):
    pipeline = pipeline or PerceptionPipeline()
    pipeline.learn_background(frames[:learn])
    return pipeline, [pipeline.process(f) for f in frames[learn:]]


def errors(results, truth):
    return [np.linalg.norm(r.estimate.position - truth(r.stamp_s))
            for r in results if r.estimate is not None]


def test_track_of_an_approaching_ball_is_accurate_under_sensor_noise(noisy_scene):
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()))
    errs = errors(results, APPROACH)
    assert len(errs) >= 20
    assert np.sqrt(np.mean(np.square(errs))) < 0.01
    est = [r.estimate for r in results if r.estimate is not None][-1]
    assert np.linalg.norm(est.velocity - [-1.2, 0.0, -0.05]) < 0.1


#: The no-false-track tests run for the constant-acceleration filter (confirmation after
#: three hits) and for the pendulum filter as the vision runs use it, confirmed after two
#: (``optobal.control.perception_frontend.VISION_CONFIRM_HITS``).
FILTERS = pytest.mark.parametrize("estimator", ["kf", "pendulum"])


def _pipeline(estimator: str) -> PerceptionPipeline:
    if estimator == "pendulum":
        start = TrackerConfig(confirm_hits=2)
        return PerceptionPipeline(
            PipelineConfig(estimator="pendulum", pendulum=PendulumTrackerConfig(start=start))
        )
    return PerceptionPipeline(PipelineConfig(estimator=estimator))


@FILTERS
def test_empty_scene_never_starts_a_track(noisy_scene, estimator):
    src = SyntheticFrameSource(STAMPS, None, camera_pose(), noisy_scene)
    _, results = run(list(src.frames()), _pipeline(estimator))
    assert all(r.estimate is None and r.detection is None for r in results)


@FILTERS
def test_a_second_moving_object_of_another_colour_is_not_tracked(noisy_scene, estimator):
    other_path = linear_path([1.3, -0.35, 0.5], [-0.3, -0.2, 0.1])  # never occludes
    other = SyntheticBall(other_path, radius_m=0.12, rgb=(40, 170, 60))
    if estimator == "kf":  # the synthetic approach is a straight line, not a pendulum
        src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), camera_pose(), noisy_scene,
                                   distractors=[other])
        _, results = run(list(src.frames()))
        errs = errors(results, APPROACH)
        assert len(errs) >= 20 and max(errs) < 0.03
    # and the green ball alone gives nothing
    src = SyntheticFrameSource(STAMPS, None, camera_pose(), noisy_scene, distractors=[other])
    _, results = run(list(src.frames()), _pipeline(estimator))
    assert all(r.estimate is None for r in results)


STATIC_PROP = SyntheticBall(lambda t: np.array([1.6, -0.45, 0.35]), radius_m=0.1)
"""A still, ball-coloured object: part of the background, never a ball to track."""


@FILTERS
def test_sudden_illumination_change_starts_no_false_track(noisy_scene, estimator):
    src = SyntheticFrameSource(STAMPS, None, camera_pose(), noisy_scene,
                               distractors=[STATIC_PROP],
                               illumination=lambda t: 1.0 if t < 0.5 else 0.6)
    pipeline, results = run(list(src.frames()), _pipeline(estimator))
    assert pipeline.detector.relearn_events >= 1  # the flood was noticed
    assert all(r.estimate is None for r in results)
    assert pipeline.detector.mode is DetectorMode.MOG2  # relearned at the new light


def lean(t: float) -> np.ndarray:
    """The head pitches forward by up to 8 degrees between 0.4 s and 0.8 s."""
    tilt = 20.0 + 8.0 * float(np.clip((t - 0.4) / 0.4, 0.0, 1.0))
    return camera_pose(tilt)


@FILTERS
def test_camera_ego_motion_neither_floods_the_foreground_nor_starts_a_false_track(
    noisy_scene, estimator
):
    src = SyntheticFrameSource(STAMPS, None, lean, noisy_scene, distractors=[STATIC_PROP])
    pipeline, results = run(list(src.frames()), _pipeline(estimator))
    assert all(r.estimate is None for r in results)
    moving = [r for r in results if 0.45 <= r.stamp_s <= 0.8]
    assert all(r.detection is None for r in moving)
    fractions = [r.detection.foreground_fraction for r in results if r.detection is not None]
    assert all(f < 0.25 for f in fractions)
    assert pipeline.detector.mode is DetectorMode.MOG2  # relearned at the new pose


def test_a_tracked_ball_stays_tracked_while_the_camera_leans(noisy_scene):
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), lean, noisy_scene)
    _, results = run(list(src.frames()))
    during = [r for r in results if 0.45 <= r.stamp_s <= 0.8]
    assert all(r.estimate is not None for r in during)
    errs = errors(during, APPROACH)
    assert max(errs) < 0.03


def test_naive_full_frame_mog2_would_flood_under_ego_motion(noisy_scene):
    """Guards the test above: without the pose check, MOG2 floods when the camera moves."""
    src = SyntheticFrameSource(STAMPS, None, lean, noisy_scene)
    frames = list(src.frames())
    pipeline = PerceptionPipeline(PipelineConfig(detector=DetectorConfig(
        max_rotation_rad=10.0, max_translation_m=10.0, flood_fraction=1.0)))
    pipeline.learn_background(frames[:LEARN])
    fractions = []
    for f in frames[LEARN:]:
        pipeline.process(f)
        fractions.append(pipeline.detector.last_foreground_fraction)
    assert max(fractions) > 0.25


def with_depth(frame: Frame, depth: np.ndarray) -> Frame:
    return dataclasses.replace(frame, depth=depth.astype(np.float32))


def test_depth_holes_at_the_centroid_do_not_lose_the_measurement(noisy_scene):
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), camera_pose(), noisy_scene)
    frames = []
    from perception.geometry import project_world_points

    for f in src.frames():
        d = f.depth.copy()
        if f.stamp_s >= LEARN * DT:
            uv, _ = project_world_points(f.intrinsics, f.camera_to_world, APPROACH(f.stamp_s)[None])
            c, r = int(uv[0, 0]), int(uv[0, 1])
            d[r - 4 : r + 5, c - 4 : c + 5] = 0.0
        frames.append(with_depth(f, d))
    _, results = run(frames)
    measured = [r for r in results if r.measurement is not None]
    assert len(measured) >= 20
    assert max(np.linalg.norm(r.measurement.position_world - APPROACH(r.stamp_s))
               for r in measured) < 0.02


def test_nan_and_inf_in_depth_are_ignored(noisy_scene):
    rng = np.random.default_rng(5)
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), camera_pose(), noisy_scene)
    frames = []
    for f in src.frames():
        d = f.depth.copy()
        bad = rng.random(d.shape)
        d[bad < 0.2] = np.nan
        d[bad > 0.85] = np.inf
        frames.append(with_depth(f, d))
    _, results = run(frames)
    errs = errors(results, APPROACH)
    assert len(errs) >= 20
    assert np.all(np.isfinite(errs)) and np.sqrt(np.mean(np.square(errs))) < 0.01


def test_ball_partly_out_of_view_gives_finite_estimates_and_no_crash(noisy_scene):
    # crosses the left image border (negative y is to the camera's right, +y left)
    path = linear_path([1.6, -0.2, 0.6], [0.0, 1.0, 0.0], t0=LEARN * DT)
    src = SyntheticFrameSource(STAMPS, ball_after(path), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()))
    ests = [r.estimate for r in results if r.estimate is not None]
    assert ests and all(np.all(np.isfinite(e.state)) for e in ests)
    errs = errors(results, path)
    assert max(errs) < 0.06


def test_ball_inside_the_minimum_range_is_measured_from_its_outline(noisy_scene):
    # comes to 0.3 m from the camera: depth reads 0 there, the silhouette still fits
    path = linear_path([1.5, 0.0, 0.75], [-1.5, 0.0, 0.0], t0=LEARN * DT)
    src = SyntheticFrameSource(STAMPS[:30], ball_after(path), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()))
    late = [r for r in results if path(r.stamp_s)[0] < 0.35 and r.detection is not None]
    assert late and all(r.measurement is not None for r in late)
    assert all(r.measurement.n_depth_pixels == 0 for r in late)  # no depth was used
    errs = [np.linalg.norm(r.measurement.position_world - path(r.stamp_s)) for r in late]
    assert max(errs) < 0.01


def test_ball_inside_the_minimum_range_is_predicted_without_the_outline_fallback(noisy_scene):
    path = linear_path([1.5, 0.0, 0.75], [-1.5, 0.0, 0.0], t0=LEARN * DT)
    src = SyntheticFrameSource(STAMPS[:30], ball_after(path), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()),
                     PerceptionPipeline(PipelineConfig(silhouette_fallback=False)))
    late = [r for r in results if path(r.stamp_s)[0] < 0.35]
    assert late and all(r.measurement is None for r in late)
    predicted = [r.estimate for r in late if r.estimate is not None]
    assert predicted  # the filter carries on through the missed frames
    used = {e.measurements_used for e in predicted}
    assert len(used) == 1
    assert all(np.all(np.isfinite(e.state)) for e in predicted)


def test_dropped_frames_and_irregular_stamps_keep_the_track(noisy_scene):
    rng = np.random.default_rng(3)
    stamps = np.cumsum(np.r_[0.0, DT + rng.uniform(-0.012, 0.012, size=40)])
    keep = np.ones(stamps.size, bool)
    keep[[12, 13, 20, 27, 28, 29]] = False  # dropped frames
    src = SyntheticFrameSource(stamps[keep], ball_after(APPROACH), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()))
    errs = errors(results, APPROACH)
    assert len(errs) >= 20 and np.sqrt(np.mean(np.square(errs))) < 0.01
    est = [r.estimate for r in results if r.estimate is not None][-1]
    assert np.linalg.norm(est.velocity - [-1.2, 0.0, -0.05]) < 0.15


def test_once_tracking_the_detector_searches_a_region_of_interest(noisy_scene):
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), camera_pose(), noisy_scene)
    _, results = run(list(src.frames()))
    rois = [r.detection.roi for r in results if r.estimate is not None and r.detection]
    w, h = noisy_scene.intrinsics.width, noisy_scene.intrinsics.height
    assert any((x1 - x0) * (y1 - y0) < 0.3 * w * h for x0, y0, x1, y1 in rois)


def test_detector_config_errors_name_field_value_and_range():
    with pytest.raises(ValueError, match=r"nmixtures=0.*\[1, 10\]"):
        DetectorConfig(nmixtures=0)
    with pytest.raises(ValueError, match="blur_ksize_px"):
        DetectorConfig(blur_ksize_px=4)
    with pytest.raises(ValueError, match="estimator"):
        PipelineConfig(estimator="ukf")  # type: ignore[arg-type]


def test_same_seed_gives_the_same_estimates(noisy_scene):
    out = []
    for _ in range(2):
        src = SyntheticFrameSource(STAMPS[:15], ball_after(APPROACH), camera_pose(), noisy_scene)
        _, results = run(list(src.frames()))
        out.append(np.array([r.estimate.state for r in results if r.estimate is not None]))
    assert out[0].size and np.array_equal(out[0], out[1])


def test_look_at_builds_an_optical_frame_camera():
    pose = look_at((0, 0, 1), (1, 0, 1))
    assert np.allclose(pose[:3, 2], [1, 0, 0])  # z forward
    assert np.allclose(pose[:3, 0], [0, -1, 0])  # x right (world -y when facing +x)
    assert np.allclose(pose[:3, 1], [0, 0, -1])  # y down


def test_a_held_ball_gives_the_release_point_and_its_track_starts_after_two_hits(noisy_scene):
    held = np.array([1.4, 0.0, 0.7])
    release = LEARN * DT

    def swing(t):  # held still, then falling away from the hold
        dt = max(t - release, 0.0)
        return held + np.array([-0.6, 0.0, -1.5]) * dt * dt

    src = SyntheticFrameSource(STAMPS, SyntheticBall(swing), camera_pose(), noisy_scene)
    pipeline, results = run(list(src.frames()))
    assert np.linalg.norm(pipeline.release_point - held) < 0.01
    measured = [k for k, r in enumerate(results) if r.measurement is not None]
    first_estimate = next(k for k, r in enumerate(results) if r.estimate is not None)
    assert first_estimate == measured[1]


def trotting(t: float) -> np.ndarray:
    """A camera on a trotting trunk: it bobs 2 cm and pitches 1 degree at 2 Hz, never
    steady for the detector's 3 mm / 0.3 deg pose check."""
    pose = camera_pose(20.0 + np.sin(2 * np.pi * 2.0 * t))
    pose[2, 3] += 0.02 * np.sin(2 * np.pi * 2.0 * t + 0.5)
    return pose


@pytest.mark.parametrize("search", [False, True])
def test_a_camera_that_never_holds_still_tracks_only_with_colour_only_search(
    noisy_scene, search
):
    """Off (the humanoid's standing camera): no background holds, so no track ever starts.
    On (`DetectorConfig.colour_only_search`, a camera on a moving trunk): the ball is
    tracked in the world frame as accurately as from a still camera's colour alone."""
    src = SyntheticFrameSource(STAMPS, ball_after(APPROACH), trotting, noisy_scene)
    config = PipelineConfig(detector=DetectorConfig(colour_only_search=search))
    pipeline, results = run(list(src.frames()), PerceptionPipeline(config))
    assert pipeline.detector.mode is DetectorMode.COLOUR_ONLY
    errs = errors(results, APPROACH)
    if not search:
        assert errs == []
    else:
        assert len(errs) >= 20  # the still camera's bound (the first test of this file)
        assert np.sqrt(np.mean(np.square(errs))) < 0.01
