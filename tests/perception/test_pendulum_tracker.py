"""The pendulum EKF (perception.pendulum) and its time to impact."""

import numpy as np
import pytest
from perception_scenes import camera_pose

from perception.frame import depth_sigma_m
from perception.geometry import Measurement
from perception.pendulum import (
    PendulumBallEstimate,
    PendulumBallTracker,
    PendulumTrackerConfig,
    pendulum_acceleration,
    propagate_pendulum,
)
from perception.pipeline import PerceptionPipeline, PipelineConfig
from perception.prediction import time_to_plane_model, time_to_plane_tracked
from perception.synthetic import PendulumTrajectory, SyntheticBall, SyntheticFrameSource
from perception.tracker import make_estimator

PIVOT = np.array([0.25, 0.0, 1.55])
PLANE = ([0.25, 0.0, 0.0], [1.0, 0.0, 0.0])  # through the bottom of the swing, normal +x
DT = 0.04
EYE = np.array([0.0, 0.0, 0.9])


def noisy_measurement(p, t, rng, lateral_sigma_m=0.00065):
    """A measurement with the sensor's depth noise (one pixel's sigma, not the median of
    25 the pipeline uses: conservative) along the ray from EYE and the centroid's 0.5 px
    across it (0.65 mm at 0.75 m, geometry.MeasurementConfig.pixel_sigma_px)."""
    ray = (p - EYE) / np.linalg.norm(p - EYE)
    sigma_r = float(depth_sigma_m(np.linalg.norm(p - EYE)))
    cov = lateral_sigma_m**2 * np.eye(3) + (sigma_r**2 - lateral_sigma_m**2) * np.outer(ray, ray)
    z = p + rng.multivariate_normal(np.zeros(3), cov)
    return Measurement(z, cov, float(z[0]), 25, t)


def swing(dh=0.13, release_s=0.013):
    pend = PendulumTrajectory(PIVOT, 1.0, dh, release_s=release_s)
    stamps = np.arange(DT, pend.bottom_time_s - 0.1, DT)  # the last 0.1 s: out of view
    return pend, stamps


def run(estimator, pend, stamps, seed):
    rng = np.random.default_rng(seed)
    return [estimator.update(t, noisy_measurement(pend.position(t), t, rng)) for t in stamps]


def test_the_model_is_the_pendulum():
    pend = PendulumTrajectory(PIVOT, 1.0, 0.2)
    t0, t1 = 0.1, 0.45
    x0 = np.concatenate([pend.position(t0), pend.velocity(t0), PIVOT])[None]
    x1 = propagate_pendulum(x0, t1 - t0)[0]
    assert np.allclose(x1[:3], pend.position(t1), atol=1e-5)
    assert np.allclose(x1[3:6], pend.velocity(t1), atol=1e-4)
    assert np.linalg.norm(x1[:3] - PIVOT) == pytest.approx(1.0, abs=1e-6)
    # at rest at the bottom the tension cancels gravity
    bottom = np.concatenate([PIVOT - [0, 0, 1.0], np.zeros(3), PIVOT])[None]
    assert np.allclose(pendulum_acceleration(bottom), 0.0, atol=1e-12)


@pytest.mark.parametrize("release_point", [True, False])
def test_pendulum_filter_converges_and_beats_finite_differences(release_point):
    pend, stamps = swing()
    v_imp = pend.impact_speed_mps
    errs = {"pendulum": [], "finite-diff": []}
    pivot_err = []
    for seed in range(4):
        runs = {}
        for kind in errs:
            est = make_estimator(kind)
            if release_point and kind == "pendulum":
                est.set_release_point(pend.position(0.0))
            runs[kind] = run(est, pend, stamps, seed)
            if kind == "pendulum":
                assert est.started_from_release is release_point
                pivot_err.append(np.linalg.norm(est.pivot - PIVOT))
        for k, t in enumerate(stamps):  # frames where both have an estimate
            if all(runs[kind][k] is not None for kind in errs):
                for kind in errs:
                    errs[kind].append(np.sum((runs[kind][k].velocity - pend.velocity(t)) ** 2))
    rms = {k: float(np.sqrt(np.mean(v))) for k, v in errs.items()}
    assert max(pivot_err) < 0.03
    assert rms["pendulum"] < 0.03 * v_imp
    assert rms["pendulum"] * 2.0 < rms["finite-diff"]  # the target: 2x


def test_release_fit_gives_early_estimates_within_target():
    pend, stamps = swing(dh=0.05)
    est = make_estimator("pendulum")
    est.set_release_point(pend.position(0.0))
    outs = run(est, pend, stamps, seed=7)
    first = next(k for k, e in enumerate(outs) if e is not None)
    assert first <= 2  # the constant-acceleration start rules (3 hits; 2 from a release)
    assert est.started_from_release
    err = [
        np.linalg.norm(outs[k].velocity - pend.velocity(stamps[k])) for k in range(first, len(outs))
    ]
    assert np.sqrt(np.mean(np.square(err))) < 0.05 * pend.impact_speed_mps  # the target
    assert max(err[-3:]) < 0.03 * pend.impact_speed_mps


def test_tracked_time_to_impact_within_10_ms_and_its_sigma_matches_monte_carlo():
    pend, stamps = swing(dh=0.09)
    est = make_estimator("pendulum")
    est.set_release_point(pend.position(0.0))
    outs = run(est, pend, stamps, seed=3)
    k = int(np.argmin(np.abs((pend.bottom_time_s - stamps) - 0.3)))
    e = outs[k]
    assert isinstance(e, PendulumBallEstimate)
    crossing = time_to_plane_model(e, *PLANE)
    assert abs(crossing.time_s - (pend.bottom_time_s - e.stamp_s)) < 0.010
    assert crossing.velocity[0] == pytest.approx(-pend.impact_speed_mps, rel=0.05)
    rng = np.random.default_rng(0)
    times = []
    for s in rng.multivariate_normal(e.pendulum_state, e.state_covariance, size=60):
        sample = PendulumBallEstimate(
            s[:3],
            s[3:6],
            e.acceleration,
            e.covariance,
            e.stamp_s,
            1,
            pivot=s[6:],
            state_covariance=e.state_covariance,
        )
        times.append(time_to_plane_tracked(sample, *PLANE).time_s)
    assert crossing.time_sigma_s == pytest.approx(np.std(times), rel=0.3)


def test_pendulum_estimator_on_synthetic_frames_through_the_pipeline(noisy_scene):
    pend = PendulumTrajectory(PIVOT, 1.0, 0.13, release_s=0.25)
    cam = camera_pose(30.0)
    stamps = np.arange(0.0, pend.bottom_time_s - 0.05, DT)
    src = SyntheticFrameSource(stamps, SyntheticBall(pend, radius_m=0.1), cam, noisy_scene)
    frames = list(src.frames())
    learn = [f for f in frames if f.stamp_s < pend.release_s]
    pipe = PerceptionPipeline(PipelineConfig(estimator="pendulum"))
    pipe.learn_background(learn)
    ests = [pipe.process(f).estimate for f in frames if f.stamp_s >= pend.release_s]
    got = [e for e in ests if e is not None]
    assert len(got) >= 5
    assert pipe.estimator.started_from_release
    vel = [np.linalg.norm(e.velocity - pend.velocity(e.stamp_s)) for e in got]
    assert np.sqrt(np.mean(np.square(vel))) < 0.03 * pend.impact_speed_mps
    assert np.linalg.norm(pipe.estimator.pivot - PIVOT) < 0.03


def test_config_and_factory_validate():
    with pytest.raises(ValueError, match="rod_length_m"):
        PendulumTrackerConfig(rod_length_m=0.0)
    with pytest.raises(ValueError, match="PendulumTrackerConfig"):
        make_estimator("pendulum", PipelineConfig().tracker)
    with pytest.raises(ValueError, match="pendulum"):
        PipelineConfig(estimator="nope")
    assert isinstance(make_estimator("pendulum"), PendulumBallTracker)
