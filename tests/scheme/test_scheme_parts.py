"""The scheme's parts on the COMAN-like model: caches of model quantities, the stiffness
schedule's alpha against eq. 4's reference implementations, the energy monitor's
re-referencing, the lean planner."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from optobal.balance.config import SchemeConfig
from optobal.balance.energy_monitor import EnergyMonitor
from optobal.balance.lean_planner import LeanPlanner, lipm_lean_fraction
from optobal.balance.lyapunov import (
    gravity_jacobian_fd,
    gravity_stiffness_bound_from_fn,
    operating_range_samples,
)
from optobal.balance.stiffness_schedule import StiffnessSchedule
from optobal.experiments.runner import robot_model
from optobal.model import RobotModel
from optobal.model.reduction import DoubleSupport
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World

K_SPRING = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])


@pytest.fixture(scope="module")
def standing():
    world = World.pendulum_impact(PendulumConfig(0.13))
    return world.state()


def test_sampled_gravity_stiffness_is_memoised_on_the_robot_file_and_home_not_the_objects(standing):
    s = standing
    a = DoubleSupport(RobotModel(coman.ROBOT_XML), s.q, s.base_position, s.base_quat_wxyz)
    b = DoubleSupport(RobotModel(coman.ROBOT_XML), s.q, s.base_position, s.base_quat_wxyz)
    ranges = ((-0.15, 0.35), (-0.1, 0.1))
    first, again = a.sampled_gravity_stiffness(*ranges), b.sampled_gravity_stiffness(*ranges)
    assert again is first and len(first) == 15  # another model object of the same file
    assert all(not h.flags.writeable for h in first)
    d = np.linspace(*ranges[0], 5)[2]  # the middle lean, the straight knee
    middle = a.gravity_stiffness(a.home_reduced() + np.array([-d, 0.0, d]))
    np.testing.assert_array_equal(first[7], middle)
    moved = DoubleSupport(a.model, s.q + 0.01, s.base_position, s.base_quat_wxyz)
    assert moved.sampled_gravity_stiffness(*ranges) is not first


@pytest.fixture(scope="module")
def double_support(standing):
    s = standing
    return DoubleSupport(robot_model(), s.q, s.base_position, s.base_quat_wxyz)


def test_the_loops_alpha_is_the_reference_bound_of_eq_4_over_the_loops_postures(double_support):
    ds, c = double_support, SchemeConfig()
    schedule = StiffnessSchedule(c, ds, K_SPRING, 0.02)
    home = ds.home_reduced()

    def posture(lean: float, knee: float) -> np.ndarray:
        return home + np.array([-lean - knee / 2, knee, lean - knee / 2])

    leans = np.linspace(*c.alpha_lean_range_rad, 5)
    knees = np.linspace(*c.alpha_knee_range_rad, 3)
    loop = [posture(d, k) for d in leans for k in knees]
    assert gravity_stiffness_bound_from_fn(ds.gravity_stiffness, loop) == schedule.alpha
    for q in (loop[0], loop[-1]):  # the loop's Hessians are eq. 4's central differences
        np.testing.assert_array_equal(
            gravity_jacobian_fd(ds.reduced_gravity, q, 1e-3), ds.gravity_stiffness(q)
        )
    box = operating_range_samples([leans[0], knees[0]], [leans[-1], knees[-1]], 3)
    coarse = gravity_stiffness_bound_from_fn(lambda x: ds.gravity_stiffness(posture(*x)), box)
    assert 0.9 * schedule.alpha < coarse <= schedule.alpha  # a subset of the loop's postures


def test_the_energy_monitor_books_reference_and_gain_jumps_so_e_sgn_sees_only_the_dynamics(
    standing,
):
    s = standing

    def at(dt: float):
        return dataclasses.replace(s, time_s=s.time_s + dt)

    k_p, tau = np.full(12, 500.0), np.full(12, 5.0)
    theta_d, moved = s.theta + 0.01, s.theta + 0.06  # the reference moves: H jumps by joules
    monitor, unbooked = EnergyMonitor(0.01, 0.02), EnergyMonitor(0.01, 0.02)
    assert monitor.sample(s, theta_d, k_p, tau) == 0 == unbooked.sample(s, theta_d, k_p, tau)
    assert monitor.sample(at(0.005), theta_d, k_p, tau) is None  # not due
    jump = monitor.energy(s, moved, k_p, tau) - monitor.energy(s, theta_d, k_p, tau)
    assert jump > 1.0
    monitor.rebook(jump)
    assert monitor.sample(at(0.01), moved, k_p, tau) == 0  # the same state: nothing moved
    assert unbooked.sample(at(0.01), moved, k_p, tau) == 1  # what E_SGN would have seen
    monitor.rebook_gains(s.theta, moved, k_p, 2 * k_p)
    assert monitor.sample(at(0.02), moved, 2 * k_p, tau) == 0
    assert monitor.last_e_sgn == -1  # no non-zero sign yet: converging, as at the start


def test_the_lean_profile_covers_the_lean_without_overshoot_switching_at_the_capture_point():
    omega, distance, push = math.sqrt(9.81 / 0.54), 0.05, 0.09
    s = np.array([lipm_lean_fraction(t, distance, omega, push) for t in np.linspace(0, 2, 2001)])
    assert s[0] == 0.0 and np.all(np.diff(s) >= 0.0) and s.max() <= 1.0
    assert s[-1] == pytest.approx(1.0, abs=1e-3)
    t1 = math.log(1.0 + distance / push) / omega  # phase 1 ends ...
    x1, v1 = push * (math.cosh(omega * t1) - 1.0), push * omega * math.sinh(omega * t1)
    assert x1 + v1 / omega == pytest.approx(distance)  # ... where the capture point arrives


def test_the_lean_planner_moves_the_reference_from_the_balanced_to_the_lean_posture(
    double_support,
):
    ds = double_support
    planner = LeanPlanner(SchemeConfig(), ds)
    assert planner.target_xy is None and not planner.leaning
    planner.force(ds.home.com[:2] + np.array([0.04, 0.0]))
    q_d, hold = planner.start(1.0)
    assert planner.leaning and hold is planner.home_hold
    np.testing.assert_array_equal(q_d, ds.home.q_sea)
    q_d, hold = planner.follow(6.0)  # long after: at the lean posture
    np.testing.assert_allclose(q_d, planner.posture.q_sea, atol=1e-9)
    np.testing.assert_allclose(hold, planner.hold(planner.posture), atol=1e-9)
    np.testing.assert_allclose(planner.posture.com[:2], planner.target_xy, atol=1e-5)
    q_d, hold = planner.stop()
    assert not planner.leaning and hold is planner.home_hold
    np.testing.assert_array_equal(q_d, ds.home.q_sea)


def test_every_robots_front_end_defaults_are_the_humanoid_scenarios():
    """One camera, one perception chain: a comparison robot's `FrontEndSettings` default to
    what the humanoid's scenario does by default (estimator, noise, drops, latency; a
    standing camera, as the humanoid's)."""
    from dataclasses import fields

    from optobal.control.perception_frontend import FrontEndSettings
    from optobal.experiments.scenario import Scenario

    humanoid = Scenario.at_level("vision", "moderate")
    settings = FrontEndSettings(rod_length_m=1.0, ball_radius_m=0.1)
    for f in fields(FrontEndSettings):
        if f.name not in ("rod_length_m", "ball_radius_m", "moving_camera"):
            assert getattr(settings, f.name) == getattr(humanoid, f.name), f.name
    assert settings.moving_camera is False
