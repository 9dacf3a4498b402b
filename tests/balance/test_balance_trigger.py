"""Paper 003 eq. 15-17: time to impact and the lean trigger."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optobal.balance import (
    first_arrival_time,
    reaches_in_time,
    time_to_impact,
    time_to_impact_from_trajectory,
    trigger_condition,
    validate_gamma_m,
)
from perception.prediction import time_to_plane
from perception.tracker import BallEstimate


@pytest.mark.parametrize(("distance", "speed"), [(1.5, 2.0), (0.3, 0.99), (2.0, 0.1)])
def test_time_to_impact_is_distance_over_speed_at_constant_velocity(distance, speed):
    assert time_to_impact(distance, speed) == pytest.approx(distance / speed, rel=1e-15)


def test_time_to_impact_is_infinite_for_a_receding_or_stopped_ball():
    assert time_to_impact(1.0, -0.5) == math.inf
    assert time_to_impact(1.0, 0.0) == math.inf
    assert time_to_impact(1.0, -0.5, -1.0) == math.inf


def test_a_ball_that_decelerates_to_rest_before_arriving_never_arrives():
    # stops after v^2 / (2 |a|) = 0.5 m < 1 m
    assert time_to_impact(1.0, 1.0, -1.0) == math.inf


def test_the_arrival_time_is_the_smallest_positive_root_of_constant_acceleration_motion():
    rng = np.random.default_rng(3)
    for _ in range(200):
        d, v, a = rng.uniform(0.05, 3.0), rng.uniform(-2.0, 3.0), rng.uniform(-3.0, 3.0)
        t = first_arrival_time(d, v, a)
        roots = np.roots([0.5 * a, v, -d]) if a != 0.0 else np.array([d / v])
        positive = [r.real for r in np.atleast_1d(roots) if abs(r.imag) < 1e-12 and r.real > 0]
        if not positive:
            assert t == math.inf
        else:
            assert t == pytest.approx(min(positive), rel=1e-9)
            assert v * t + 0.5 * a * t * t == pytest.approx(d, rel=1e-9)


def test_a_receding_ball_pulled_back_arrives_on_the_later_root():
    t = time_to_impact(1.0, -1.0, 2.0)  # moves away, turns at t = 0.5 s, comes back
    assert t > 0.5
    assert -1.0 * t + 0.5 * 2.0 * t * t == pytest.approx(1.0)


def test_time_to_impact_rejects_a_negative_distance():
    with pytest.raises(ValueError, match="distance_m"):
        time_to_impact(-0.1, 1.0)


def test_time_to_impact_from_a_predicted_trajectory_interpolates_the_zero_crossing():
    times = np.linspace(0.0, 1.0, 11)
    distances = 0.8 - 2.0 * times  # crosses 0 at 0.4 s
    assert time_to_impact_from_trajectory(times, distances) == pytest.approx(0.4)
    assert time_to_impact_from_trajectory(times, 0.8 + times) == math.inf
    assert time_to_impact_from_trajectory(times, -0.1 - times) == 0.0


def test_trigger_fires_exactly_when_t_res_reaches_gamma_m_times_t_b():
    assert trigger_condition(0.5, 0.5 / 0.8, 0.8)
    assert not trigger_condition(0.5, 0.5 / 0.8 + 1e-6, 0.8)
    assert trigger_condition(0.5, 0.1, 0.8)


def test_trigger_never_fires_for_a_ball_that_never_arrives():
    assert not trigger_condition(0.5, math.inf, 0.5)


def test_the_first_trigger_of_an_approaching_ball_leaves_time_to_reach_the_posture():
    t_res, gamma_m, frame_s = 0.6, 0.7, 0.04
    speed, start = 2.0, 3.0
    fired = None
    for k in range(200):
        t_b = time_to_impact(max(start - speed * k * frame_s, 0.0), speed)
        if trigger_condition(t_res, t_b, gamma_m):
            fired = t_b
            break
    assert fired is not None
    assert reaches_in_time(t_res, fired)  # eq. 16 holds at the trigger
    assert fired <= t_res / gamma_m  # the condition held ...
    previous_t_b = fired + frame_s  # constant speed: one frame earlier
    assert not trigger_condition(t_res, previous_t_b, gamma_m)  # ... and not one frame earlier


@pytest.mark.parametrize("gamma_m", [0.0, 1.0, -0.2, 1.5, math.nan, math.inf])
def test_gamma_m_outside_the_open_unit_interval_is_rejected_naming_it(gamma_m):
    with pytest.raises(ValueError, match=r"gamma_M.*\(0, 1\)"):
        validate_gamma_m(gamma_m)
    with pytest.raises(ValueError, match="gamma_M"):
        trigger_condition(0.5, 1.0, gamma_m)


def test_the_arrival_time_agrees_with_the_loops_constant_acceleration_plane_crossing():
    """The loop's t_B (`perception.prediction.time_to_plane`, the constant-acceleration model)
    against eq. 15's reference implementations, analytic and from a sampled path."""
    rng = np.random.default_rng(8)
    times = np.linspace(0.0, 5.0, 5001)
    arrived = 0
    for _ in range(100):
        d, v, a = rng.uniform(0.2, 2.0), rng.uniform(0.1, 3.0), rng.uniform(-1.0, 3.0)
        estimate = BallEstimate(
            np.array([d, 0.3, 0.7]), np.array([-v, 0.1, 0.0]), np.array([-a, 0.0, -9.81]),
            np.eye(9) * 1e-6, 0.0, 5,
        )
        crossing = time_to_plane(estimate, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
        t_b = time_to_impact(d, v, a)
        if crossing is None:
            assert t_b == math.inf or t_b > 5.0
            continue
        arrived += 1
        assert crossing.time_s == pytest.approx(t_b, rel=1e-9)
        path = d - v * times - 0.5 * a * times**2
        assert time_to_impact_from_trajectory(times, path) == pytest.approx(t_b, abs=1e-5)
    assert 50 < arrived < 100  # some balls stop short
