import numpy as np
import pytest

from perception.evaluation import replay_summary
from perception.frame import depth_sigma_m
from perception.geometry import Measurement
from perception.prediction import closest_approach, threat, time_to_plane
from perception.synthetic import PendulumTrajectory
from perception.tracker import (
    BallEstimate,
    FiniteDifferenceEstimator,
    KalmanBallTracker,
    TrackerConfig,
    constant_acceleration_transition,
    make_estimator,
)

EYE = np.array([0.0, 0.0, 0.9])
SMOOTH = TrackerConfig(jerk_psd=10.0)
"""Tuned for slow, smooth motion (the default, 400, is tuned for the 1 m pendulum swing)."""


def noisy_measurement(p, t, rng, pixel_sigma_m=0.0015):
    """A measurement with the depth-model noise along the ray from EYE."""
    ray = (p - EYE) / np.linalg.norm(p - EYE)
    sigma_r = float(depth_sigma_m(np.linalg.norm(p - EYE))) * 3.0
    helper = np.array([0.0, 0.0, 1.0])
    e1 = np.cross(ray, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ray, e1)
    basis = np.column_stack([e1, e2, ray])
    cov = basis @ np.diag([pixel_sigma_m**2, pixel_sigma_m**2, sigma_r**2]) @ basis.T
    z = p + rng.multivariate_normal(np.zeros(3), cov)
    return Measurement(z, cov, float(z[0]), 25, t)


def velocity_rmse(estimator, pend, stamps, rng, skip=8):
    errs = []
    for k, t in enumerate(stamps):
        est = estimator.update(t, noisy_measurement(pend.position(t), t, rng))
        if est is not None and k >= skip:
            errs.append(np.sum((est.velocity - pend.velocity(t)) ** 2))
    return float(np.sqrt(np.mean(errs)))


def test_kalman_filter_beats_five_frame_differences_on_velocity_under_the_noise_model():
    # a long pendulum: about 25 frames from release to the bottom
    pend = PendulumTrajectory([0.25, 0.0, 3.55], 3.0, 0.2)
    stamps = np.arange(0.0, pend.bottom_time_s - 0.1, 0.04)
    kf, fd = [], []
    for seed in range(5):
        kf.append(velocity_rmse(make_estimator("kf", SMOOTH), pend, stamps,
                                np.random.default_rng(seed)))
        fd.append(velocity_rmse(make_estimator("finite-diff"), pend, stamps,
                                np.random.default_rng(seed)))
    assert np.mean(kf) < 0.5 * np.mean(fd)
    assert np.mean(kf) < 0.05 * pend.impact_speed_mps


def test_kalman_filter_converges_on_a_constant_velocity_ball():
    rng = np.random.default_rng(1)
    kf = KalmanBallTracker(SMOOTH)
    v = np.array([-1.5, 0.1, 0.0])
    est = None
    for k in range(40):
        t = 0.04 * k
        est = kf.update(t, noisy_measurement(np.array([2.5, 0.0, 0.7]) + v * t, t, rng))
    assert est is not None
    assert np.linalg.norm(est.velocity - v) < 0.05
    assert np.all(np.linalg.eigvalsh(est.covariance) > 0)


def test_track_starts_after_the_configured_consistent_detections():
    rng = np.random.default_rng(2)
    kf = KalmanBallTracker(TrackerConfig(confirm_hits=4))
    outs = [kf.update(0.04 * k, noisy_measurement(np.array([2.0, 0.0, 0.7]), 0.04 * k, rng))
            for k in range(6)]
    assert [o is not None for o in outs] == [False, False, False, True, True, True]


def test_outlier_outside_the_gate_is_rejected_and_the_track_predicts_through_it():
    rng = np.random.default_rng(3)
    kf = KalmanBallTracker(SMOOTH)
    for k in range(10):
        kf.update(0.04 * k, noisy_measurement(np.array([2.0, 0.0, 0.7]), 0.04 * k, rng))
    bad = noisy_measurement(np.array([2.0, 0.5, 0.7]), 0.4, rng)
    est = kf.update(0.4, bad)
    assert est is not None and kf.rejected == 1
    assert np.linalg.norm(est.position - [2.0, 0.0, 0.7]) < 0.01


def test_track_is_lost_after_too_many_misses_and_predicts_before():
    rng = np.random.default_rng(4)
    kf = KalmanBallTracker(TrackerConfig(max_misses=3))
    for k in range(10):
        kf.update(0.04 * k, noisy_measurement(np.array([2.0 - 0.04 * k, 0.0, 0.7]), 0.04 * k, rng))
    used = kf.update(0.40, None).measurements_used
    assert kf.update(0.44, None).measurements_used == used
    assert kf.update(0.48, None) is not None
    assert kf.update(0.52, None) is None and not kf.is_tracking


def test_decreasing_stamps_raise():
    kf = KalmanBallTracker()
    kf.update(1.0, None)
    with pytest.raises(ValueError, match="stamp_s"):
        kf.update(0.5, None)


def test_finite_differences_are_exact_for_constant_acceleration_with_irregular_stamps():
    a = np.array([0.5, -0.2, -9.81])
    v0 = np.array([-1.0, 0.2, 1.0])
    fd = FiniteDifferenceEstimator()
    stamps = [0.0, 0.03, 0.08, 0.11, 0.16, 0.2]
    est = None
    for t in stamps:
        p = v0 * t + 0.5 * a * t * t
        est = fd.update(t, Measurement(p, np.eye(3) * 1e-6, 1.0, 25, t))
    assert est is not None
    assert np.allclose(est.velocity, v0 + a * 0.2) and np.allclose(est.acceleration, a)


def test_constant_acceleration_transition_integrates_exactly():
    f = constant_acceleration_transition(0.5)
    x = np.r_[1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 1.0, 0.0, -2.0]
    y = f @ x
    assert np.allclose(y[:3], x[:3] + 0.5 * x[3:6] + 0.125 * x[6:])


def estimate(p, v, a=(0.0, 0.0, 0.0), cov=None, t=0.0):
    return BallEstimate(np.array(p, float), np.array(v, float), np.array(a, float),
                        np.eye(9) * 1e-4 if cov is None else cov, t, 10)


def test_time_to_plane_for_a_constant_velocity_ball_is_distance_over_speed():
    est = estimate([2.0, 0.1, 0.6], [-1.6, 0.0, 0.0])
    crossing = time_to_plane(est, [0.25, 0.0, 0.0], [1.0, 0.0, 0.0])
    assert crossing is not None
    assert crossing.time_s == pytest.approx((2.0 - 0.25) / 1.6)  # eq. 15
    assert np.allclose(crossing.velocity, [-1.6, 0.0, 0.0])
    assert crossing.time_sigma_s > 0


def test_time_to_plane_uncertainty_matches_monte_carlo():
    rng = np.random.default_rng(0)
    cov = np.diag([1e-4, 1e-4, 1e-4, 4e-3, 4e-3, 4e-3, 1e-2, 1e-2, 1e-2])
    est = estimate([1.5, 0.0, 0.6], [-1.2, 0.0, 0.0], [-2.0, 0.0, 0.0], cov)
    crossing = time_to_plane(est, [0.25, 0, 0], [1, 0, 0])
    samples = rng.multivariate_normal(est.state, cov, size=4000)
    times = [time_to_plane(estimate(s[:3], s[3:6], s[6:]), [0.25, 0, 0], [1, 0, 0]).time_s
             for s in samples]
    assert crossing.time_sigma_s == pytest.approx(np.std(times), rel=0.1)


def test_ball_moving_away_never_reaches_the_plane():
    assert time_to_plane(estimate([2.0, 0, 0.6], [1.0, 0, 0]), [0.25, 0, 0], [1, 0, 0]) is None


def test_threat_is_true_for_a_path_through_the_robot_and_false_beside_it():
    centre = [0.0, 0.0, 0.55]
    through = estimate([2.0, 0.0, 0.55], [-1.5, 0.0, 0.0])
    beside = estimate([2.0, 0.8, 0.55], [-1.5, 0.0, 0.0])
    assert threat(through, centre, 0.25, horizon_s=2.0)
    assert not threat(beside, centre, 0.25, horizon_s=2.0)
    assert not threat(through, centre, 0.25, horizon_s=0.5)  # not within the horizon
    assert closest_approach(beside, centre, 2.0).distance_m == pytest.approx(0.8, abs=1e-3)


def test_replay_summary_scores_a_known_offset():
    gt_t = np.arange(0.0, 1.0, 0.01)
    gt_p = np.column_stack([2.0 - 1.5 * gt_t, np.zeros_like(gt_t), np.full_like(gt_t, 0.6)])
    ests = [estimate([2.0 - 1.5 * t + 0.003, 0.0, 0.6], [-1.5, 0.0, 0.0], t=t)
            for t in np.arange(0.0, 0.9, 0.04)]
    s = replay_summary(ests + [None], (gt_t, gt_p), processing_times_s=[0.001] * 24,
                       impact_plane=([0.8, 0, 0], [1, 0, 0]))
    assert s.frames == 24 and s.estimates == 23
    assert s.position_rmse_m == pytest.approx(0.003)
    assert s.velocity_rmse_mps == pytest.approx(0.0, abs=1e-9)
    assert s.tti_error_s == pytest.approx(0.003 / 1.5, abs=1e-6)  # 3 mm farther: later
    assert s.tti_true_s == pytest.approx(0.3, abs=0.03)
    assert s.latency_median_s == pytest.approx(0.001)
    assert "position RMSE" in s.to_markdown()


def _release_track(release_point, start, step, hits=4):
    tracker = KalmanBallTracker()
    tracker.set_release_point(None if release_point is None else np.array(release_point))
    confirmed_at = None
    for k in range(hits):
        p = np.array(start) + k * np.array(step)
        m = Measurement(p, np.eye(3) * 1e-6, 0.5, 25, 0.04 * k)
        if tracker.update(0.04 * k, m) is not None and confirmed_at is None:
            confirmed_at = k + 1
    return confirmed_at


def test_a_ball_leaving_its_hold_is_confirmed_after_two_hits():
    assert _release_track([0.5, 0.0, 0.7], [0.49, 0.0, 0.7], [-0.02, 0.0, -0.005]) == 2


def test_without_a_release_point_a_track_needs_three_hits():
    assert _release_track(None, [0.49, 0.0, 0.7], [-0.02, 0.0, -0.005]) == 3


def test_a_track_starting_far_from_the_hold_needs_three_hits():
    assert _release_track([0.5, 0.0, 0.7], [0.9, 0.3, 0.7], [-0.02, 0.0, -0.005]) == 3


def test_a_track_moving_toward_the_hold_needs_three_hits():
    assert _release_track([0.5, 0.0, 0.7], [0.54, 0.0, 0.7], [-0.02, 0.0, 0.0]) == 3
