"""Paper 003 eq. 10, 19-29: impedance bounds, distributions and the stiffness-rise rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
from balance_models import PlanarChain

from optobal.balance import (
    closed_loop_stiffness,
    convergent_gains,
    damping_weights,
    divergent_gains,
    double_support_selection,
    k_d_max,
    k_d_min,
    k_p_max_from_saturation,
    k_p_min_from_eigenvalue_bound,
    min_eigenvalue,
    operating_range_samples,
    rate_limited_stiffness,
    stiffness_band,
    stiffness_may_rise,
    stiffness_weights,
    t_d_matrix,
)
from optobal.balance.fixed_gain import rotor_damping
from optobal.balance.stiffness_schedule import k_p_min_static
from optobal.robots import coman

S_M = double_support_selection()
SPRINGS = np.full(6, 395.0)  # COMAN sagittal SEA springs [N m/rad]
ROTOR = np.full(6, 0.1387)  # COMAN reflected motor inertia [kg m^2]
TAU_G = np.array([60.0, -15.0, 25.0])  # ankle, knee, hip gravity torques of a lean [N m]


def _quadratic_terms(e, w, u, t, j_norm, xi):
    """a, b, c of READINGS' quadratic in A = sqrt(k_P,max), from scalar norms."""
    return e, 2 * xi * math.sqrt(j_norm) * w, u - t


def test_k_p_max_is_the_positive_root_of_the_saturation_quadratic():
    rng = np.random.default_rng(6)
    for _ in range(200):
        q_e, dth = rng.normal(scale=0.05, size=6), rng.normal(scale=2.0, size=6)
        u_gc, tau = rng.normal(scale=5.0, size=6), np.full(6, rng.uniform(30.0, 80.0))
        xi = rng.uniform(0.5, 1.5)
        res = k_p_max_from_saturation(q_e, dth, u_gc, tau, ROTOR, xi)
        a, b, c = _quadratic_terms(*map(np.linalg.norm, (q_e, dth, u_gc, tau)), 0.1387, xi)
        assert res.ok and res.sqrt_k_p_max > 0.0
        assert a * res.sqrt_k_p_max**2 + b * res.sqrt_k_p_max + c == pytest.approx(0.0, abs=1e-9)
        assert res.k_p_max == pytest.approx(res.sqrt_k_p_max**2)
        assert res.discriminant == pytest.approx((b * b - 4 * a * c) / 4)


def test_k_p_max_with_its_damping_uses_exactly_the_torque_limit_in_eq21():
    q_e, dth = np.full(6, 0.02), np.full(6, 0.5)
    u_gc, tau = np.full(6, 3.0), np.full(6, 40.0)
    k = k_p_max_from_saturation(q_e, dth, u_gc, tau, ROTOR).k_p_max
    torque = k * np.linalg.norm(q_e) + np.linalg.norm(u_gc)
    torque += k_d_max(k, ROTOR) * np.linalg.norm(dth)
    assert torque == pytest.approx(np.linalg.norm(tau))


def test_negative_discriminant_is_reported_and_clamped_without_an_exception():
    res = k_p_max_from_saturation(
        np.full(6, 0.1), np.zeros(6), np.full(6, 50.0), np.full(6, 40.0), ROTOR, k_p_floor=120.0
    )
    assert res.discriminant < 0.0
    assert res.status == "negative_discriminant" and not res.ok
    assert res.k_p_max == 120.0 and math.isnan(res.sqrt_k_p_max)


def test_gravity_compensation_above_the_torque_limit_is_reported_and_clamped():
    res = k_p_max_from_saturation(
        np.full(6, 1e-4), np.full(6, 5.0), np.full(6, 50.0), np.full(6, 40.0), ROTOR, k_p_floor=7.0
    )
    assert res.discriminant >= 0.0
    assert res.status == "gravity_compensation_saturates" and res.k_p_max == 7.0


def test_k_p_max_without_error_or_motion_is_unbounded_and_takes_the_ceiling():
    res = k_p_max_from_saturation(
        np.zeros(6), np.zeros(6), np.zeros(6), np.full(6, 40.0), ROTOR, k_p_ceiling=2000.0
    )
    assert res.status == "unbounded" and res.k_p_max == 2000.0


def test_k_p_max_above_the_ceiling_is_clamped_to_it():
    res = k_p_max_from_saturation(
        np.full(6, 1e-3), np.zeros(6), np.zeros(6), np.full(6, 40.0), ROTOR, k_p_ceiling=500.0
    )
    assert res.status == "clamped_to_ceiling" and res.k_p_max == 500.0
    assert res.sqrt_k_p_max**2 > 500.0


def _worst_closed_loop_eig(alpha, k_p):
    """Smallest eigenvalue of T_D - blockdiag(alpha I, 0), the worst gravity of eq. 4."""
    return min_eigenvalue(closed_loop_stiffness(t_d_matrix(S_M, SPRINGS, k_p), alpha * np.eye(3)))


def test_k_p_min_makes_the_closed_loop_stiffness_positive_definite_for_any_gravity_within_alpha():
    w_k = stiffness_weights(TAU_G, S_M)
    alpha = 250.0
    bound = k_p_min_from_eigenvalue_bound(alpha, S_M, SPRINGS, w_k, margin_n_m_per_rad=1.0)
    assert bound.feasible
    t_d = t_d_matrix(S_M, SPRINGS, bound.k_p_min * w_k)
    rng = np.random.default_rng(7)
    for _ in range(200):
        g = rng.normal(size=(3, 3))
        g = g + g.T
        g *= rng.uniform(0.0, alpha) / np.linalg.norm(g, 2)  # ||dtau_g/dq|| <= alpha
        assert np.all(np.linalg.eigvalsh(closed_loop_stiffness(t_d, g)) > 0.0)
    assert _worst_closed_loop_eig(alpha, bound.k_p_min * w_k) > 0.0


def test_k_p_min_is_tight_a_lower_gain_fails_the_bound_under_worst_case_gravity():
    w_k = stiffness_weights(TAU_G, S_M)
    alpha = 250.0
    k_min = k_p_min_from_eigenvalue_bound(alpha, S_M, SPRINGS, w_k).k_p_min
    assert _worst_closed_loop_eig(alpha, k_min * w_k) == pytest.approx(0.0, abs=1e-6)
    assert _worst_closed_loop_eig(alpha, 0.98 * k_min * w_k) < 0.0


def test_k_p_min_is_infeasible_when_gravity_outgrows_the_springs_themselves():
    w_k = stiffness_weights(TAU_G, S_M)
    bound = k_p_min_from_eigenvalue_bound(2 * 395.0 + 1.0, S_M, SPRINGS, w_k)
    assert not bound.feasible and bound.k_p_min == math.inf


def test_w_k_has_unit_norm_follows_gravity_torque_magnitudes_and_is_equal_left_and_right():
    w = stiffness_weights(TAU_G, S_M, min_weight=0.0)
    assert np.linalg.norm(w) == pytest.approx(1.0)
    np.testing.assert_allclose(w[:3], w[3:])
    expected = np.abs(TAU_G) / np.linalg.norm(np.abs(TAU_G)) / math.sqrt(2)
    np.testing.assert_allclose(w[:3], expected)


def test_w_k_floors_a_drive_without_gravity_torque_and_stays_unit_norm():
    w = stiffness_weights(np.array([60.0, 0.0, 20.0]), S_M, min_weight=0.1)
    assert np.linalg.norm(w) == pytest.approx(1.0)
    assert w[1] == pytest.approx(0.1 * w.max())
    assert np.allclose(stiffness_weights(np.zeros(3), S_M), 1 / math.sqrt(6))


def test_w_d_puts_weight_one_on_the_drive_with_the_largest_j_k_p_and_shares_by_its_root():
    k_p = np.array([400.0, 100.0, 25.0, 400.0, 100.0, 25.0])
    w_d = damping_weights(ROTOR, k_p)
    assert w_d.max() == pytest.approx(1.0)
    np.testing.assert_allclose(w_d, np.sqrt(k_p / 400.0))


def test_k_d_max_gives_a_single_drive_the_desired_damping_ratio():
    k_p, xi = 300.0, 0.8
    k_d = k_d_max(k_p, [0.1387], xi)
    assert k_d / (2 * math.sqrt(0.1387 * k_p)) == pytest.approx(xi)  # zeta of J s^2 + k_d s + k


def test_k_d_max_uses_the_largest_and_k_d_min_the_smallest_motor_inertia():
    inertia = np.array([0.1, 0.2, 0.1, 0.2, 0.1, 0.2])
    assert k_d_max(300.0, inertia) == pytest.approx(2 * math.sqrt(0.2 * 300.0))  # eq. 20, ||J||
    assert k_d_min(300.0, inertia, 0.5) == pytest.approx(math.sqrt(0.1 * 300.0))  # eq. 29


def test_convergent_and_divergent_gains_distribute_their_scalars_by_w_k_and_w_d():
    w_k = stiffness_weights(TAU_G, S_M)
    high = convergent_gains(900.0, w_k, ROTOR)
    low = divergent_gains(150.0, w_k, ROTOR)
    np.testing.assert_allclose(high.k_p, 900.0 * w_k)
    assert high.k_d.max() == pytest.approx(k_d_max(900.0, ROTOR))
    np.testing.assert_allclose(low.k_p, 150.0 * w_k)
    assert low.k_d.max() == pytest.approx(k_d_min(150.0, ROTOR))
    assert np.all(low.k_d < high.k_d)


def test_stiffness_band_lets_stability_win_when_saturation_allows_less_than_k_p_min():
    assert stiffness_band(200.0, 100.0).high == 200.0
    assert stiffness_band(200.0, 100.0).status == "saturation_below_stability_bound"
    assert stiffness_band(100.0, 200.0) == (100.0, 200.0, "ok")


def test_stiffness_may_rise_only_while_converging_with_a_near_zero_error():
    small, large = np.full(6, 1e-4), np.full(6, 1e-2)
    assert stiffness_may_rise(-1, small, 1e-3)
    assert not stiffness_may_rise(1, small, 1e-3)
    assert not stiffness_may_rise(0, small, 1e-3)
    assert not stiffness_may_rise(-1, large, 1e-3)


def test_a_stiffness_rise_is_free_at_zero_error_and_blocked_at_rest_with_an_error():
    now, target = np.full(6, 100.0), np.full(6, 500.0)
    free = rate_limited_stiffness(now, target, np.zeros(6), np.zeros(6), np.full(6, 10.0), 1e-3)
    np.testing.assert_allclose(free.k_p, target)
    stuck = rate_limited_stiffness(
        now, target, np.full(6, 0.01), np.zeros(6), np.full(6, 10.0), 1e-3
    )
    np.testing.assert_allclose(stuck.k_p, now)
    closed = rate_limited_stiffness(
        now, target, np.zeros(6), np.zeros(6), np.full(6, 10.0), 1e-3, rise_allowed=False
    )
    np.testing.assert_allclose(closed.k_p, now)


def test_a_stiffness_decrease_always_passes_in_full():
    now, target = np.full(6, 500.0), np.full(6, 100.0)
    step = rate_limited_stiffness(now, target, np.full(6, 0.1), np.zeros(6), np.zeros(6), 1e-3)
    np.testing.assert_allclose(step.k_p, target)
    assert step.injected_j == 0.0


def test_rate_limited_rise_injects_at_most_the_dissipated_energy_and_uses_all_of_it():
    now, target = np.full(6, 100.0), np.full(6, 500.0)
    e, v, damp, dt = np.full(6, 0.01), np.full(6, 0.3), np.full(6, 12.0), 1e-3
    step = rate_limited_stiffness(now, target, e, v, damp, dt)
    dissipated = dt * v @ (damp * v)
    assert 0.0 < step.scale < 1.0
    assert 0.5 * e @ ((step.k_p - now) * e) == pytest.approx(dissipated)
    np.testing.assert_allclose((step.k_p - now) / (target - now), step.scale)  # shape kept


def test_random_states_keep_gains_in_band_positive_definite_and_eq10_true():
    rng = np.random.default_rng(8)
    dt = 1e-3  # [s] control step
    for _ in range(300):
        alpha = rng.uniform(20.0, 500.0)
        tau_g = rng.normal(scale=40.0, size=3)
        w_k = stiffness_weights(tau_g, S_M)
        low = k_p_min_from_eigenvalue_bound(alpha, S_M, SPRINGS, w_k, 1.0)
        assert low.feasible
        sat = k_p_max_from_saturation(
            rng.normal(scale=0.02, size=6),
            rng.normal(scale=1.0, size=6),
            rng.normal(scale=3.0, size=6),
            np.full(6, rng.uniform(5.0, 60.0)),
            ROTOR,
            k_p_floor=0.0,
            k_p_ceiling=5000.0,
        )
        band = stiffness_band(low.k_p_min, sat.k_p_max)
        k_now = rng.uniform(band.low, band.high) * w_k
        e = rng.normal(scale=10.0 ** rng.uniform(-5, -1), size=6)
        v = rng.normal(scale=10.0 ** rng.uniform(-3, 0), size=6)
        damp = divergent_gains(band.low, w_k, ROTOR).k_d + 0.5  # K_D + D
        may_rise = stiffness_may_rise(int(rng.choice([-1, 1])), e, 1e-3)
        for target_scale in (band.high, band.low):
            step = rate_limited_stiffness(k_now, target_scale * w_k, e, v, damp, dt, may_rise)
            assert np.all(step.k_p >= band.low * w_k * (1 - 1e-12))
            assert np.all(step.k_p <= band.high * w_k * (1 + 1e-12))
            assert _worst_closed_loop_eig(alpha, step.k_p) > 0.0
            injected = 0.5 * e @ ((step.k_p - k_now) * e)
            assert injected <= dt * v @ (damp * v) * (1 + 1e-9) + 1e-15  # eq. 10 over dt
            if not may_rise:
                assert np.all(step.k_p <= k_now)


def test_the_loops_k_p_min_is_where_the_closed_loop_stiffness_of_eq_6_turns_positive_definite():
    """`k_p_min_static` (the loop: Schur complement plus the gravity Hessians) against eq. 6's
    T_D and eq. 7's closed-loop stiffness (reference implementations), on a planar chain."""
    chain = PlanarChain()
    samples = operating_range_samples([-0.1, 0.0, -0.2], [0.1, 0.3, 0.1], 3)
    jacobians = [chain.tau_g_jacobian(q) for q in samples]  # dtau_g/dq = -d^2 U/dq^2
    w_k = stiffness_weights(TAU_G, S_M)
    k = k_p_min_static([-g for g in jacobians], S_M, SPRINGS, w_k, 0.0)
    assert 0.0 < k < math.inf

    def worst(scale: float) -> float:
        t_d = t_d_matrix(S_M, SPRINGS, scale * w_k)
        return min(min_eigenvalue(closed_loop_stiffness(t_d, g)) for g in jacobians)

    assert worst(k * (1 + 1e-4)) > 0.0 > worst(k * (1 - 1e-4))


def test_the_loops_floor_on_k_p_max_is_the_stiffness_band_of_eq_7_and_22():
    """The loop clamps k_P,max at k_P,min inside `k_p_max_from_saturation`; `stiffness_band`
    (reference implementation) gives the same gain, in every status."""
    rng = np.random.default_rng(9)
    statuses = set()
    for _ in range(300):
        q_e, dth = rng.normal(0, 0.05, 6) * rng.integers(2), rng.normal(0, 0.5, 6)
        u_gc, tau = rng.normal(0, 30, 6), np.full(6, rng.uniform(10, 80))
        floor = rng.uniform(0, 600)
        ceiling = floor + rng.uniform(0, 2000) if rng.random() < 0.8 else math.inf
        raw = k_p_max_from_saturation(q_e, dth, u_gc, tau, ROTOR, 1.0, 0.0, ceiling)
        loop = k_p_max_from_saturation(q_e, dth, u_gc, tau, ROTOR, 1.0, floor, ceiling)
        assert loop.k_p_max == stiffness_band(floor, raw.k_p_max).high
        statuses.add(loop.status)
    assert {"ok", "clamped_to_floor", "gravity_compensation_saturates"} <= statuses


def test_the_loops_damping_is_eq_20_28_29_with_the_springs_added_under_the_root():
    """The loop's K_D = 2 zeta sqrt(J (K_P + K)) (`rotor_damping`, the fixed-gain baselines')
    against eq. 20, 28-29 (reference implementations): equal without springs for a
    distribution whose largest weight is 1, larger with them."""
    inertia = np.full(6, coman.ROTOR_INERTIA)
    w = stiffness_weights(TAU_G, S_M)
    w = w / w.max()
    for k, xi in ((900.0, 0.7), (150.0, 1.0)):
        loop = rotor_damping(k * w, np.zeros(6), xi)
        np.testing.assert_allclose(convergent_gains(k, w, inertia, xi).k_d, loop, rtol=1e-12)
        np.testing.assert_allclose(divergent_gains(k, w, inertia, xi).k_d, loop, rtol=1e-12)
        np.testing.assert_allclose(damping_weights(inertia, k * w) * k_d_max(k, inertia, xi), loop)
        assert k_d_min(k, inertia, xi) == pytest.approx(k_d_max(k, inertia, xi))  # one J
        assert np.all(rotor_damping(k * w, SPRINGS, xi) > loop)
