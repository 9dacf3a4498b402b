"""Stiffness matrices, gravity-stiffness bound and Lyapunov energy (paper 003, sec. II).

Convention (DESIGN.md, "The balance scheme"): double support is reduced to ``j = 3``
link DoF ``q = [ankle, knee, hip]`` pitch, each driven by a left and a right SEA, so
``n = 6`` drives ``theta``. ``S_m`` (n x j) maps link to drive coordinates; the
default drive order is ``[left ankle, left knee, left hip, right ankle, right knee,
right hip]`` (see :func:`double_support_selection`). Every function takes ``S_m`` as
an argument, so other reductions work too.

All functions are pure: numbers and arrays in, numbers, arrays or NamedTuples out.
Spring stiffness ``K`` and gains ``K_P`` may be given as diagonals ``(n,)`` or as
``(n, n)`` matrices.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Central-difference step [rad] for :func:`gravity_jacobian_fd`: the truncation error
#: is O(h^2) and the round-off error O(eps / h); h ~ eps^(1/3) ~ 6e-6 balances them.
FD_STEP_RAD = 6e-6


def double_support_selection(n_legs: int = 2, n_dof: int = 3) -> FloatArray:
    """Selection matrix ``S_m`` of eq. (1)-(2) for double support.

    Drive ``i`` of leg ``l`` (``l * n_dof + i``) drives link DoF ``i``: ``S_m`` is
    ``n_legs`` identity blocks stacked, ``(n_legs * n_dof, n_dof)`` = (6, 3) by default,
    drive order ``[L ankle, L knee, L hip, R ankle, R knee, R hip]``.
    """
    if n_legs < 1:
        raise ValueError(f"n_legs must be >= 1, got {n_legs}")
    if n_dof < 1:
        raise ValueError(f"n_dof must be >= 1, got {n_dof}")
    return np.vstack([np.eye(n_dof)] * n_legs)  # (n, j)


def _as_matrix(name: str, value: ArrayLike, size: int) -> FloatArray:
    """A diagonal ``(size,)`` or full ``(size, size)`` argument as a matrix."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    if arr.ndim == 1:
        if arr.shape != (size,):
            raise ValueError(f"{name} must have {size} entries, got shape {arr.shape}")
        return np.diag(arr)
    if arr.shape != (size, size):
        raise ValueError(f"{name} must be ({size},) or ({size}, {size}), got shape {arr.shape}")
    return arr


def _selection(s_m: ArrayLike) -> FloatArray:
    s = np.asarray(s_m, dtype=float)
    if s.ndim != 2 or s.shape[0] < 1 or s.shape[1] < 1:
        raise ValueError(f"s_m must be a 2-D (n, j) matrix, got shape {s.shape}")
    return s


def _diagonal(name: str, value: ArrayLike, size: int) -> FloatArray:
    """Diagonal of a ``(size,)``/``(size, size)`` diagonal argument; rejects off-diagonals."""
    mat = _as_matrix(name, value, size)
    if not np.allclose(mat, np.diag(np.diag(mat))):
        raise ValueError(f"{name} must be diagonal (paper 003 eq. 1-5)")
    return np.diag(mat).copy()


def k_t_matrix(s_m: ArrayLike, spring_stiffness: ArrayLike) -> FloatArray:
    """Passive spring stiffness matrix ``K_T`` of eq. (26), (j + n) x (j + n).

    ``K_T = [[S_m^T K S_m, -S_m^T K], [-K S_m, K]]`` [N m/rad]: the Hessian of the
    spring energy ``1/2 (S_m q - theta)^T K (S_m q - theta)``. It is positive
    semidefinite and singular (null vectors ``[q; S_m q]``: moving link and motors
    together stretches no spring), so ``lambda_m(K_T) = 0`` for every ``K``.

    Reference implementation (not called by the scheme's loop, which works on the Schur
    complement :func:`link_side_stiffness`): ``tests/balance`` checks that the closed loop's
    stiffness built from it turns positive definite where the loop's ``k_p_min_static`` puts
    k_P,min.

    Args:
        s_m: selection matrix, (n, j).
        spring_stiffness: ``K``, (n,) or (n, n) [N m/rad].
    """
    s = _selection(s_m)
    n, _ = s.shape
    k = _as_matrix("spring_stiffness", spring_stiffness, n)
    return np.block([[s.T @ k @ s, -s.T @ k], [-k @ s, k]])  # (j+n, j+n)


def h_matrix(k_p: ArrayLike, n_dof: int) -> FloatArray:
    """``H(K_P) = [[0, 0], [0, K_P]]`` of eq. (27), (j + n) x (j + n) [N m/rad].

    Reference implementation (not called by the scheme's loop, which works on the Schur
    complement :func:`link_side_stiffness`): ``tests/balance`` checks that the closed loop's
    stiffness built from it turns positive definite where the loop's ``k_p_min_static`` puts
    k_P,min.
    """
    if n_dof < 1:
        raise ValueError(f"n_dof must be >= 1, got {n_dof}")
    kp_arr = np.asarray(k_p, dtype=float)
    n = kp_arr.shape[0] if kp_arr.ndim >= 1 else 1
    kp = _as_matrix("k_p", kp_arr, n)
    out = np.zeros((n_dof + n, n_dof + n))
    out[n_dof:, n_dof:] = kp
    return out  # (j+n, j+n)


def t_d_matrix(s_m: ArrayLike, spring_stiffness: ArrayLike, k_p: ArrayLike) -> FloatArray:
    """Closed-loop stiffness matrix ``T_D`` of eq. (6), (j + n) x (j + n) [N m/rad].

    ``T_D = [[S_m^T K S_m, -S_m^T K], [-K S_m, K_P + K]] = K_T + H(K_P)``
    (eq. 26-27): the Hessian of spring plus motor-P-controller energy in
    ``q_F = [q; theta]``; gravity is not included (see :func:`closed_loop_stiffness`).

    Reference implementation (not called by the scheme's loop, which works on the Schur
    complement :func:`link_side_stiffness`): ``tests/balance`` checks that the closed loop's
    stiffness built from it turns positive definite where the loop's ``k_p_min_static`` puts
    k_P,min.

    Args:
        s_m: selection matrix, (n, j).
        spring_stiffness: ``K``, (n,) or (n, n) [N m/rad].
        k_p: motor position gains ``K_P``, (n,) or (n, n) [N m/rad].
    """
    s = _selection(s_m)
    n, j = s.shape
    return k_t_matrix(s, spring_stiffness) + h_matrix(_as_matrix("k_p", k_p, n), j)


def closed_loop_stiffness(t_d: ArrayLike, gravity_jacobian: ArrayLike) -> FloatArray:
    """Hessian of the closed-loop potential with gravity, ``T_D - blockdiag(dtau_g/dq, 0)``.

    With ``tau_g = -dU_g/dq`` (eq. 4), the potential of eq. (8) has Hessian
    ``T_D + blockdiag(d^2 U_g/dq^2, 0) = T_D - blockdiag(dtau_g/dq, 0)`` [N m/rad]. The
    equilibrium is unique and ``V_T >= 0`` when this is positive definite for every
    configuration; eq. (7) is the sufficient condition for it. The gravity block is
    symmetrised (a Hessian is symmetric; a numerical Jacobian may not be exactly).

    Reference implementation (not called by the scheme's loop, which works on the Schur
    complement :func:`link_side_stiffness`): ``tests/balance`` checks that the closed loop's
    stiffness built from it turns positive definite where the loop's ``k_p_min_static`` puts
    k_P,min.

    Args:
        t_d: ``T_D`` of eq. (6), (j+n, j+n) [N m/rad].
        gravity_jacobian: ``dtau_g/dq``, (j, j) [N m/rad].
    """
    t = np.asarray(t_d, dtype=float)
    g = np.asarray(gravity_jacobian, dtype=float)
    j = g.shape[0]
    if g.shape != (j, j) or t.ndim != 2 or t.shape[0] != t.shape[1] or t.shape[0] < j:
        raise ValueError(
            f"need t_d (j+n, j+n) and gravity_jacobian (j, j), got {t.shape} and {g.shape}"
        )
    out = t.copy()
    out[:j, :j] -= 0.5 * (g + g.T)
    return out  # (j+n, j+n)


def link_side_stiffness(s_m: ArrayLike, spring_stiffness: ArrayLike, k_p: ArrayLike) -> FloatArray:
    """Link-side stiffness of SEA springs in series with the motor P loop, (j, j) [N m/rad].

    The Schur complement of the motor block of ``T_D`` (eq. 6):
    ``T_D / (K_P + K) = S_m^T diag(k_i k_P,i / (k_i + k_P,i)) S_m``: each drive is its
    spring in series with its position gain, drives of one DoF add in parallel. Since
    ``K_P + K`` is positive definite, ``T_D - blockdiag(alpha I, 0)`` is positive
    (semi)definite exactly when this matrix minus ``alpha I`` is (used for eq. 24-25).

    Args:
        s_m: selection matrix, (n, j).
        spring_stiffness: diagonal ``K``, (n,) or (n, n), entries > 0 [N m/rad].
        k_p: diagonal ``K_P``, (n,) or (n, n), entries >= 0 [N m/rad].
    """
    s = _selection(s_m)
    n, _ = s.shape
    k = _diagonal("spring_stiffness", spring_stiffness, n)
    kp = _diagonal("k_p", k_p, n)
    if np.any(k <= 0.0):
        raise ValueError(f"spring_stiffness must be > 0 [N m/rad], got {k}")
    if not np.all(np.isfinite(kp) & (kp >= 0.0)):
        raise ValueError(f"k_p must be finite and >= 0 [N m/rad], got {kp}")
    series = k * kp / (k + kp)  # (n,)
    return s.T @ np.diag(series) @ s  # (j, j)


def min_eigenvalue(matrix: ArrayLike) -> float:
    """``lambda_m`` of eq. (7): the smallest eigenvalue of the symmetric part of a matrix."""
    a = np.asarray(matrix, dtype=float)
    return float(np.linalg.eigvalsh(0.5 * (a + a.T))[0])


def gravity_stiffness_bound(jacobians: Iterable[ArrayLike], safety_factor: float = 1.0) -> float:
    """Gravity-stiffness bound ``alpha`` of eq. (4), (7) [N m/rad].

    ``alpha = safety_factor * max_k ||dtau_g/dq (q_k)||_2`` over sampled configurations
    of the operating range (operator 2-norm, as eq. 4 states). A sampled maximum can
    miss the supremum between samples: ``safety_factor >= 1`` buys that back.

    Args:
        jacobians: iterable of (j, j) gravity-torque Jacobians ``dtau_g/dq`` [N m/rad],
            e.g. contact-consistent ones of the 3-DoF double-support reduction.
        safety_factor: multiplier >= 1 on the sampled maximum.
    """
    if not (math.isfinite(safety_factor) and safety_factor >= 1.0):
        raise ValueError(f"safety_factor must be finite and >= 1, got {safety_factor}")
    best = -math.inf
    for idx, jac in enumerate(jacobians):
        g = np.asarray(jac, dtype=float)
        if g.ndim != 2 or g.shape[0] != g.shape[1]:
            raise ValueError(f"jacobians[{idx}] must be square (j, j), got shape {g.shape}")
        if not np.all(np.isfinite(g)):
            raise ValueError(f"jacobians[{idx}] has non-finite entries")
        best = max(best, float(np.linalg.norm(g, ord=2)))
    if best == -math.inf:
        raise ValueError("jacobians must contain at least one (j, j) matrix, got none")
    return safety_factor * best


def gravity_stiffness_bound_from_fn(
    jacobian_fn: Callable[[FloatArray], ArrayLike],
    samples: Iterable[ArrayLike],
    safety_factor: float = 1.0,
) -> float:
    """``alpha`` of eq. (4), (7) from a callable ``q -> dtau_g/dq`` and sample configurations.

    Reference implementation (not called by the scheme's loop, which takes
    :func:`gravity_stiffness_bound` of the model's memoised Hessians,
    ``DoubleSupport.sampled_gravity_stiffness``): ``tests/scheme`` checks that it gives the
    loop's alpha over the loop's postures.

    Args:
        jacobian_fn: maps a (j,) configuration [rad] to the (j, j) Jacobian [N m/rad]
            (e.g. Pinocchio's gravity derivatives reduced to double support).
        samples: iterable of (j,) configurations [rad] covering the operating range
            (see :func:`operating_range_samples`).
        safety_factor: multiplier >= 1 on the sampled maximum.
    """
    return gravity_stiffness_bound(
        (jacobian_fn(np.asarray(q, dtype=float)) for q in samples), safety_factor
    )


def operating_range_samples(
    lower: ArrayLike, upper: ArrayLike, points_per_axis: int = 5
) -> FloatArray:
    """Grid of configurations over a box ``[lower, upper]`` [rad], corners included.

    Returns ``(points_per_axis ** j, j)``; deterministic, so ``alpha`` is reproducible.

    Reference implementation (not called by the scheme's loop, which samples leans and knee
    offsets, ``DoubleSupport.sampled_gravity_stiffness``): ``tests/scheme`` checks that
    alpha over this grid of the same box (3 per axis, a subset of the loop's postures) stays
    within the loop's.
    """
    lo = np.atleast_1d(np.asarray(lower, dtype=float))
    hi = np.atleast_1d(np.asarray(upper, dtype=float))
    if lo.shape != hi.shape or lo.ndim != 1:
        raise ValueError(f"lower and upper must be (j,) of one shape, got {lo.shape}, {hi.shape}")
    if np.any(hi < lo):
        raise ValueError(f"upper must be >= lower, got lower={lo}, upper={hi}")
    if points_per_axis < 1:
        raise ValueError(f"points_per_axis must be >= 1, got {points_per_axis}")
    if points_per_axis == 1:
        return (0.5 * (lo + hi))[None, :]
    axes = [np.linspace(a, b, points_per_axis) for a, b in zip(lo, hi, strict=True)]
    return np.array(list(itertools.product(*axes)))  # (p^j, j)


def gravity_jacobian_fd(
    tau_g_fn: Callable[[FloatArray], ArrayLike], q: ArrayLike, step_rad: float = FD_STEP_RAD
) -> FloatArray:
    """Central-difference ``dtau_g/dq`` (j, j) [N m/rad] for eq. (4) when only ``tau_g`` is known.

    Reference implementation (not called by the scheme's loop, whose Hessians are
    ``DoubleSupport.gravity_stiffness``: the same central differences, of the holding
    torques): ``tests/scheme`` checks the two agree to the last bit.

    Args:
        tau_g_fn: maps (j,) configuration [rad] to (j,) gravity torques [N m].
        q: configuration (j,) [rad].
        step_rad: difference step [rad], > 0.
    """
    if not step_rad > 0.0:
        raise ValueError(f"step_rad must be > 0, got {step_rad}")
    q0 = np.atleast_1d(np.asarray(q, dtype=float))
    cols = []
    for i in range(q0.size):
        dq = np.zeros_like(q0)
        dq[i] = step_rad
        plus = np.asarray(tau_g_fn(q0 + dq), dtype=float)
        minus = np.asarray(tau_g_fn(q0 - dq), dtype=float)
        cols.append((plus - minus) / (2.0 * step_rad))
    return np.column_stack(cols)  # (j, j)


def block_inertia(link_inertia: ArrayLike, motor_inertia: ArrayLike) -> FloatArray:
    """``M = blockdiag(M_j(q), J)`` of eq. (8), (j + n) x (j + n) [kg m^2].

    Reference implementation (not called by the scheme's loop, whose V_T is the whole
    robot's closed-loop energy, ``energy_monitor.closed_loop_energy``): ``tests/balance``
    checks that energy differs from :func:`lyapunov_energy` by a constant.

    Args:
        link_inertia: ``M_j(q)``, (j, j) [kg m^2].
        motor_inertia: ``J``, (n,) or (n, n) [kg m^2].
    """
    mj = np.atleast_2d(np.asarray(link_inertia, dtype=float))
    jm_arr = np.asarray(motor_inertia, dtype=float)
    n = jm_arr.shape[0] if jm_arr.ndim >= 1 else 1
    jm = _as_matrix("motor_inertia", jm_arr, n)
    j = mj.shape[0]
    out = np.zeros((j + n, j + n))
    out[:j, :j] = mj
    out[j:, j:] = jm
    return out  # (j+n, j+n)


class LyapunovEnergy(NamedTuple):
    """Terms of ``V_T`` (eq. 8) [J]."""

    kinetic: float  # 1/2 dq_F^T M dq_F
    elastic: float  # 1/2 q_E^T T_D q_E
    gravity: float  # U_g(q) - U_g(q_d) + q_E^T [tau_g(q_d); 0]
    total: float  # V_T


def lyapunov_energy(
    q_e: ArrayLike,
    dq_f: ArrayLike,
    inertia: ArrayLike,
    t_d: ArrayLike,
    gravity_potential_q: float,
    gravity_potential_qd: float,
    tau_g_qd: ArrayLike,
) -> LyapunovEnergy:
    """Lyapunov energy ``V_T`` of eq. (8) [J].

    ``V_T = 1/2 dq_F^T M dq_F + 1/2 q_E^T T_D q_E + U_g(q) - U_g(q_d)
    + q_E^T [tau_g(q_d); 0]``, with ``q_E = q_F - q_F,d`` and ``q_F = [q; theta]``.
    The gravity term is the first-order remainder of ``U_g`` about ``q_d``
    (``tau_g = -dU_g/dq``), so ``V_T >= 0`` whenever eq. (7) holds and ``V_T = 0`` only at
    the equilibrium. ``theta_d`` is the motor position of the equilibrium (for the
    gravity-compensated law of eq. 5, ``S_m^T K (theta_d - S_m q_d) = -tau_g(q_d)``).

    Reference implementation (not called by the scheme's loop, whose V_T is the whole
    robot's closed-loop energy, ``energy_monitor.closed_loop_energy``): ``tests/balance``
    checks that energy differs from :func:`lyapunov_energy` by a constant.

    Args:
        q_e: ``q_E = [q - q_d; theta - theta_d]``, (j+n,) [rad].
        dq_f: ``[dq; dtheta]``, (j+n,) [rad/s].
        inertia: ``M = blockdiag(M_j(q), J)``, (j+n, j+n) [kg m^2]
            (:func:`block_inertia`).
        t_d: ``T_D`` of eq. (6), (j+n, j+n) [N m/rad].
        gravity_potential_q: ``U_g(q)`` [J].
        gravity_potential_qd: ``U_g(q_d)`` [J].
        tau_g_qd: ``tau_g(q_d)``, (j,) [N m].
    """
    e = np.asarray(q_e, dtype=float)
    v = np.asarray(dq_f, dtype=float)
    m = np.asarray(inertia, dtype=float)
    t = np.asarray(t_d, dtype=float)
    tg = np.atleast_1d(np.asarray(tau_g_qd, dtype=float))
    size = e.shape[0]
    if e.shape != (size,) or v.shape != (size,) or m.shape != (size, size) or t.shape != m.shape:
        raise ValueError(
            f"q_e, dq_f must be (j+n,) and inertia, t_d (j+n, j+n); got {e.shape}, {v.shape}, "
            f"{m.shape}, {t.shape}"
        )
    if tg.shape[0] >= size:
        raise ValueError(f"tau_g_qd must be (j,) with j < {size}, got shape {tg.shape}")
    kinetic = 0.5 * float(v @ m @ v)
    elastic = 0.5 * float(e @ t @ e)
    gravity = gravity_potential_q - gravity_potential_qd + float(e[: tg.shape[0]] @ tg)
    return LyapunovEnergy(kinetic, elastic, gravity, kinetic + elastic + gravity)


def energy_sign(v_t_now: float, v_t_prev: float, deadband_j: float = 0.0) -> int:
    """``E_SGN = sgn(V_T(i) - V_T(i-1))`` of eq. (18): +1 diverging, -1 converging.

    Args:
        v_t_now: ``V_T(i)`` [J].
        v_t_prev: ``V_T(i-1)`` [J].
        deadband_j: changes with ``|dV| <= deadband_j`` [J] return 0 (noise guard; 0 is
            the paper's plain sign).
    """
    if not deadband_j >= 0.0:
        raise ValueError(f"deadband_j must be >= 0 [J], got {deadband_j}")
    dv = v_t_now - v_t_prev
    if not math.isfinite(dv):
        raise ValueError(f"V_T must be finite, got {v_t_now} and {v_t_prev}")
    if abs(dv) <= deadband_j:
        return 0
    return 1 if dv > 0.0 else -1
