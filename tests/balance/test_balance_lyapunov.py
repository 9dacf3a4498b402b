"""Paper 003 eq. 4, 6-9, 18, 26-27: stiffness matrices, alpha, V_T and E_SGN."""

from __future__ import annotations

import numpy as np
import pytest
from balance_models import PlanarChain, SeaPendulum

from optobal.balance import (
    block_inertia,
    closed_loop_stiffness,
    double_support_selection,
    energy_sign,
    gravity_jacobian_fd,
    gravity_stiffness_bound,
    gravity_stiffness_bound_from_fn,
    h_matrix,
    k_p_min_from_eigenvalue_bound,
    k_t_matrix,
    link_side_stiffness,
    lyapunov_energy,
    min_eigenvalue,
    operating_range_samples,
    t_d_matrix,
)
from optobal.balance.energy_monitor import closed_loop_energy

SPRINGS = np.full(6, 395.0)  # COMAN sagittal SEA springs [N m/rad] (DESIGN.md)
CHAIN = PlanarChain()
LOWER = np.array([-0.3, 0.0, -0.5])  # an ankle/knee/hip operating box [rad]
UPPER = np.array([0.3, 0.6, 0.3])


def _central_difference(fn, q, h=1e-6):
    """The test's own finite-difference Jacobian, independent of the code under test."""
    q = np.asarray(q, dtype=float)
    return np.column_stack([(fn(q + h * e) - fn(q - h * e)) / (2 * h) for e in np.eye(q.size)])


def test_the_analytic_chain_jacobian_matches_finite_differences_of_its_gravity_torques():
    rng = np.random.default_rng(0)
    for q in rng.uniform(LOWER, UPPER, size=(20, 3)):
        fd = _central_difference(CHAIN.tau_g, q)
        np.testing.assert_allclose(CHAIN.tau_g_jacobian(q), fd, rtol=1e-6, atol=1e-6)
        grad_u = _central_difference(lambda x: np.atleast_1d(CHAIN.potential(x)), q)[0]
        np.testing.assert_allclose(-grad_u, CHAIN.tau_g(q), atol=1e-6)  # tau_g = -dU/dq


def test_gravity_jacobian_fd_agrees_with_the_analytic_chain_jacobian():
    q = np.array([0.1, 0.3, -0.2])
    np.testing.assert_allclose(
        gravity_jacobian_fd(CHAIN.tau_g, q), CHAIN.tau_g_jacobian(q), rtol=1e-7, atol=1e-7
    )


def test_alpha_is_the_largest_operator_norm_of_finite_difference_gravity_jacobians():
    samples = operating_range_samples(LOWER, UPPER, points_per_axis=4)
    fd_norms = [np.linalg.norm(_central_difference(CHAIN.tau_g, q), 2) for q in samples]
    alpha = gravity_stiffness_bound_from_fn(CHAIN.tau_g_jacobian, samples)
    assert alpha == pytest.approx(max(fd_norms), rel=1e-6)
    assert alpha == pytest.approx(
        gravity_stiffness_bound(CHAIN.tau_g_jacobian(q) for q in samples), rel=1e-12
    )


def test_alpha_bounds_the_gravity_jacobian_at_every_sample_and_scales_with_the_safety_factor():
    samples = operating_range_samples(LOWER, UPPER, points_per_axis=3)
    alpha = gravity_stiffness_bound_from_fn(CHAIN.tau_g_jacobian, samples)
    for q in samples:
        assert np.linalg.norm(CHAIN.tau_g_jacobian(q), 2) <= alpha + 1e-9
    assert gravity_stiffness_bound_from_fn(
        CHAIN.tau_g_jacobian, samples, safety_factor=1.5
    ) == pytest.approx(1.5 * alpha)


def test_alpha_of_a_single_upright_pendulum_is_its_gravity_stiffness_m_g_l():
    chain = PlanarChain(
        masses_kg=np.array([30.0, 0.0, 0.0]), com_fraction=np.array([1.0, 0.5, 0.5])
    )
    alpha = gravity_stiffness_bound([chain.tau_g_jacobian(np.zeros(3))])
    assert alpha == pytest.approx(30.0 * 9.81 * 0.29)


@pytest.mark.parametrize(
    ("jacobians", "safety", "word"),
    [([], 1.0, "at least one"), ([np.ones((2, 3))], 1.0, "square"), ([np.eye(3)], 0.5, "safety")],
)
def test_alpha_rejects_empty_nonsquare_or_unsafe_inputs_naming_the_problem(jacobians, safety, word):
    with pytest.raises(ValueError, match=word):
        gravity_stiffness_bound(jacobians, safety_factor=safety)


def test_operating_range_samples_cover_the_box_corners():
    samples = operating_range_samples(LOWER, UPPER, points_per_axis=2)
    assert samples.shape == (8, 3)
    assert {tuple(s) for s in samples} == {
        (a, b, c)
        for a in (LOWER[0], UPPER[0])
        for b in (LOWER[1], UPPER[1])
        for c in (LOWER[2], UPPER[2])
    }


def test_t_d_is_k_t_plus_h_of_k_p_and_symmetric():
    s_m = double_support_selection()
    k_p = np.linspace(100.0, 600.0, 6)
    t_d = t_d_matrix(s_m, SPRINGS, k_p)
    assert t_d.shape == (9, 9)
    np.testing.assert_allclose(t_d, k_t_matrix(s_m, SPRINGS) + h_matrix(k_p, 3))
    np.testing.assert_allclose(t_d, t_d.T)
    assert min_eigenvalue(t_d) > 0.0


def test_k_t_is_singular_along_rigid_motions_so_eq25_taken_literally_would_ignore_the_springs():
    s_m = double_support_selection()
    k_t = k_t_matrix(s_m, SPRINGS)
    q = np.array([0.3, -0.2, 0.1])
    rigid = np.concatenate([q, s_m @ q])  # links and motors moving together
    np.testing.assert_allclose(k_t @ rigid, 0.0, atol=1e-12)
    assert min_eigenvalue(k_t) == pytest.approx(0.0, abs=1e-9)
    assert min_eigenvalue(h_matrix(np.full(6, 500.0), 3)) == 0.0
    rng = np.random.default_rng(1)
    x = rng.normal(size=9)
    stretch = s_m @ x[:3] - x[3:]
    assert x @ k_t @ x == pytest.approx(stretch @ (SPRINGS * stretch))


def test_link_side_stiffness_is_the_series_spring_and_gain_schur_complement_of_t_d():
    s_m = double_support_selection()
    k_p = np.array([200.0, 300.0, 50.0, 80.0, 900.0, 400.0])
    t_d = t_d_matrix(s_m, SPRINGS, k_p)
    schur = t_d[:3, :3] - t_d[:3, 3:] @ np.linalg.solve(t_d[3:, 3:], t_d[3:, :3])
    link = link_side_stiffness(s_m, SPRINGS, k_p)
    np.testing.assert_allclose(link, schur, rtol=1e-10)
    series = SPRINGS * k_p / (SPRINGS + k_p)
    np.testing.assert_allclose(np.diag(link), series[:3] + series[3:])


def test_closed_loop_stiffness_loses_positive_definiteness_exactly_when_gravity_exceeds_it():
    s_m = double_support_selection()
    k_p = np.full(6, 300.0)
    t_d = t_d_matrix(s_m, SPRINGS, k_p)
    lam = min_eigenvalue(link_side_stiffness(s_m, SPRINGS, k_p))
    assert min_eigenvalue(closed_loop_stiffness(t_d, 0.999 * lam * np.eye(3))) > 0.0
    assert min_eigenvalue(closed_loop_stiffness(t_d, 1.001 * lam * np.eye(3))) < 0.0


def _pendulum_energy(model: SeaPendulum, q, dq, theta, dtheta) -> float:
    t_d = t_d_matrix(model.s_m, model.spring, model.k_p)
    inertia = block_inertia(np.array([[model.link_inertia]]), model.motor_inertia)
    q_e = np.concatenate([[q - model.q_d], theta - model.theta_d])
    dq_f = np.concatenate([[dq], dtheta])
    return lyapunov_energy(
        q_e,
        dq_f,
        inertia,
        t_d,
        model.potential(q),
        model.potential(model.q_d),
        np.array([model.tau_g(model.q_d)]),
    ).total


def _model_at_k_p_min() -> SeaPendulum:
    base = SeaPendulum()
    w = np.array([0.8, 0.6])
    bound = k_p_min_from_eigenvalue_bound(base.alpha, base.s_m, base.spring, w, 1.0)
    return SeaPendulum(k_p=bound.k_p_min * w)


def test_v_t_is_non_negative_on_random_states_and_zero_only_at_the_equilibrium():
    model = _model_at_k_p_min()
    assert _pendulum_energy(model, model.q_d, 0.0, model.theta_d, np.zeros(2)) == pytest.approx(
        0.0, abs=1e-12
    )
    rng = np.random.default_rng(2)
    for _ in range(500):
        scale = 10.0 ** rng.uniform(-4, 0)
        dq_e = scale * rng.normal(size=3)
        vel = rng.normal(size=3) * (rng.random() < 0.5)
        v = _pendulum_energy(model, model.q_d + dq_e[0], vel[0], model.theta_d + dq_e[1:], vel[1:])
        assert v > 0.0


def test_v_t_would_go_negative_if_gains_were_below_k_p_min():
    weak = SeaPendulum(k_p=np.array([20.0, 20.0]))  # series stiffness 2*19 << m g l
    v = _pendulum_energy(weak, weak.q_d + 0.2, 0.0, weak.theta_d + 0.2, np.zeros(2))
    assert v < 0.0


def _simulate(model: SeaPendulum, duration_s=0.4, dt=1e-4, sample_every=10):
    """RK4 of eq. 1, 2, 5 with a push; returns sampled V_T and the integrated power."""

    def push(t):  # [N m]: a 0.1 s push, then free motion
        return 25.0 if 0.05 <= t < 0.15 else 0.0

    state = np.concatenate([[model.q_d + 0.02, 0.0], model.theta_d, np.zeros(2), [0.0]])
    energies, works = [], []
    for i in range(int(round(duration_s / dt)) + 1):
        if i % sample_every == 0:
            energies.append(_pendulum_energy(model, state[0], state[1], state[2:4], state[4:6]))
            works.append(state[6])
        t = i * dt
        k1 = model.derivative(state, push(t))
        k2 = model.derivative(state + 0.5 * dt * k1, push(t + 0.5 * dt))
        k3 = model.derivative(state + 0.5 * dt * k2, push(t + 0.5 * dt))
        k4 = model.derivative(state + dt * k3, push(t + dt))
        state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(energies), np.array(works)


def test_v_t_changes_by_the_external_work_minus_motor_damping_as_eq9_states():
    energies, works = _simulate(_model_at_k_p_min())
    np.testing.assert_allclose(np.diff(energies), np.diff(works), atol=1e-6 * energies.max() + 1e-9)


def test_e_sgn_has_the_sign_of_dv_dt_along_a_simulated_trajectory():
    energies, works = _simulate(_model_at_k_p_min())
    dv_true = np.diff(works)  # integral of dV/dt over each sample period (eq. 9 + push)
    signs = np.array([energy_sign(energies[i], energies[i - 1]) for i in range(1, len(energies))])
    clear = np.abs(dv_true) > 1e-6 * energies.max()
    assert np.any(signs[clear] > 0) and np.any(signs[clear] < 0)  # both phases present
    np.testing.assert_array_equal(signs[clear], np.sign(dv_true[clear]))


def test_e_sgn_is_zero_inside_the_deadband_and_rejects_a_negative_deadband():
    assert energy_sign(1.0005, 1.0, deadband_j=1e-3) == 0
    assert energy_sign(1.1, 1.0, deadband_j=1e-3) == 1
    assert energy_sign(0.9, 1.0) == -1
    with pytest.raises(ValueError, match="deadband_j"):
        energy_sign(1.0, 1.0, deadband_j=-1.0)


def test_the_loops_energy_is_v_t_of_eq_8_up_to_a_constant():
    """The scheme's V_T (`closed_loop_energy`: kinetic + gravity + springs + motor loops - the
    hold torques' work) against eq. 8's reference implementation, on the SEA pendulum."""
    model = _model_at_k_p_min()
    tau_hold = model.spring * (model.theta_d - model.q_d)  # what each spring carries at q_d
    rng = np.random.default_rng(5)
    offsets = []
    for _ in range(200):
        q, dq = model.q_d + rng.normal(0, 0.1), rng.normal(0, 1.0)
        theta, dtheta = model.theta_d + rng.normal(0, 0.1, 2), rng.normal(0, 1.0, 2)
        kinetic = 0.5 * model.link_inertia * dq**2 + 0.5 * float(model.motor_inertia @ dtheta**2)
        springs = 0.5 * float(model.spring @ (theta - q) ** 2)
        h = closed_loop_energy(
            kinetic, model.potential(q), springs, theta, model.theta_d, model.k_p, tau_hold
        )
        offsets.append(h - _pendulum_energy(model, q, dq, theta, dtheta))
    np.testing.assert_allclose(offsets, offsets[0], atol=1e-9)
