"""Impedance bounds, gain distribution and the stiffness-rise rule (paper 003, sec. IV).

Scalars ``k_P,max`` (eq. 20-22) and ``k_P,min`` (eq. 24-27) are distributed over the
``n`` drives by ``W_K`` (eq. 23); damping ``k_D,max`` / ``k_D,min`` (eq. 20, 29) by
``W_D`` (eq. 28). Stiffness may rise only where it injects no energy (eq. 19) and
then only as fast as eq. (10) allows. Conventions as in
:mod:`optobal.balance.lyapunov` (j = 3 link DoF, n = 6 drives, ``S_m`` (n, j)).
Weights and gains are returned as diagonals ``(n,)``.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from optobal.balance.lyapunov import link_side_stiffness, min_eigenvalue

FloatArray = NDArray[np.float64]

#: Default floor of a W_K weight relative to the largest weight (eq. 23). A straight
#: knee carries almost no gravity torque, yet eq. (5) needs K_P positive definite and
#: eq. (24)-(25) needs every DoF's drives stiff enough to hold gravity; 10 % keeps
#: every drive at least a tenth of the most loaded drive's gain.
DEFAULT_MIN_WEIGHT = 0.1

#: Total gravity torque [N m] below which eq. (23)'s weights are undefined (0 / 0) and
#: uniform weights are used: far below any joint torque of a 30 kg robot.
ZERO_TORQUE_N_M = 1e-9

#: Relative tolerance of the bisection for k_P,min (eq. 24-25): 1e-10 is far below any
#: physical meaning and costs ~40 iterations of a 3x3 eigenvalue problem.
K_P_MIN_RTOL = 1e-10

#: Cap on doubling the bisection bracket for k_P,min: 2^200 x alpha is beyond any gain.
_MAX_DOUBLINGS = 200


def _vector_norm(name: str, value: ArrayLike) -> float:
    arr = np.asarray(value, dtype=float)
    flat = arr.ravel()
    # np.linalg.norm's own arithmetic (sqrt of the BLAS dot) without its dispatch; a
    # finite sum of squares needs finite entries, so only an inf / NaN sum is checked
    sq = float(flat.dot(flat))
    if not math.isfinite(sq) and not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {arr}")
    return math.sqrt(sq)


def _diag_vector(name: str, value: ArrayLike, size: int | None = None) -> FloatArray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 2:
        if arr.shape[0] != arr.shape[1] or not np.allclose(arr, np.diag(np.diag(arr))):
            raise ValueError(f"{name} must be diagonal, got a non-diagonal {arr.shape} matrix")
        arr = np.diag(arr).copy()
    elif arr.ndim == 0:
        arr = np.full(size if size is not None else 1, float(arr))
    if arr.ndim != 1 or (size is not None and arr.shape != (size,)):
        raise ValueError(f"{name} must be ({size},) or ({size}, {size}), got shape {arr.shape}")
    if not np.isfinite(arr).all():  # the ndarray method: half the cost of np.all
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def _inertia_diag(motor_inertia: ArrayLike) -> FloatArray:
    j = _diag_vector("motor_inertia", motor_inertia)
    if (j <= 0.0).any():
        raise ValueError(f"motor_inertia must be > 0 [kg m^2], got {j}")
    return j


def _check_xi(xi_d: float) -> None:
    if not (math.isfinite(xi_d) and xi_d > 0.0):
        raise ValueError(f"xi_d must be finite and > 0, got {xi_d}")


KpMaxStatus = Literal[
    "ok",
    "clamped_to_floor",
    "clamped_to_ceiling",
    "unbounded",
    "gravity_compensation_saturates",
    "negative_discriminant",
]


class KpMax(NamedTuple):
    """Result of :func:`k_p_max_from_saturation` (eq. 20-22)."""

    k_p_max: float  # usable scalar k_P,max, clamped to [floor, ceiling] [N m/rad]
    sqrt_k_p_max: float  # positive root A of the quadratic (nan when none) [sqrt(N m/rad)]
    discriminant: float  # left side of eq. (22) [N m]; < 0: no real root
    status: KpMaxStatus  # "ok" or why the value was clamped

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def k_p_max_from_saturation(
    position_error: ArrayLike,
    motor_velocity: ArrayLike,
    gravity_compensation: ArrayLike,
    torque_limit: ArrayLike,
    motor_inertia: ArrayLike,
    xi_d: float = 1.0,
    k_p_floor: float = 0.0,
    k_p_ceiling: float = math.inf,
) -> KpMax:
    """Scalar ``k_P,max`` that just saturates the actuators (eq. 20-22) [N m/rad].

    Eq. (21) with eq. (20) inserted, in ``A = sqrt(k_P,max)`` (READINGS.md):
    ``A^2 ||q_E|| + A (2 xi_d sqrt(||J||) ||dtheta||) + (||u_gc|| - ||tau_m||) = 0``;
    its discriminant / 4 is eq. (22),
    ``xi_d^2 ||dtheta||^2 ||J|| - ||q_E|| ||u_gc|| + ||q_E|| ||tau_m||``. The positive
    root is ``A = 2 (||tau_m|| - ||u_gc||) / (b + sqrt(b^2 - 4 a c))`` (the usual root,
    written so it stays exact as ``||q_E|| -> 0``). Never raises on the state: when
    ``||tau_m|| <= ||u_gc||`` (gravity compensation alone saturates; no positive root)
    or the discriminant is negative, ``k_p_floor`` is returned with that ``status``; a
    zero error and velocity leave the gain unbounded (``k_p_ceiling``, "unbounded").

    Args:
        position_error: ``q_E = S_m q_d - theta``, (n,) [rad].
        motor_velocity: ``dtheta``, (n,) [rad/s].
        gravity_compensation: ``u_gc``, (n,) [N m].
        torque_limit: ``tau_m`` limits without saturation, (n,) or their norm [N m].
        motor_inertia: ``J``, (n,), (n, n) or scalar [kg m^2]; ``||J||`` is its
            operator norm.
        xi_d: desired damping ratio > 0 (1 in the convergent case).
        k_p_floor: lower clamp >= 0 [N m/rad] (e.g. k_P,min).
        k_p_ceiling: upper clamp >= floor [N m/rad].
    """
    e = _vector_norm("position_error", position_error)
    w = _vector_norm("motor_velocity", motor_velocity)
    u = _vector_norm("gravity_compensation", gravity_compensation)
    t = _vector_norm("torque_limit", torque_limit)
    j_norm = float(_inertia_diag(motor_inertia).max())
    _check_k_p_clamps(xi_d, k_p_floor, k_p_ceiling)
    b = 2.0 * xi_d * math.sqrt(j_norm) * w
    c = u - t
    disc = xi_d**2 * w**2 * j_norm - e * u + e * t  # eq. (22) = (b^2 - 4 a c) / 4
    if disc < 0.0:
        return KpMax(k_p_floor, math.nan, disc, "negative_discriminant")
    if c >= 0.0:
        return KpMax(k_p_floor, math.nan, disc, "gravity_compensation_saturates")
    denom = b + 2.0 * math.sqrt(disc)  # b + sqrt(b^2 - 4 a c)
    if denom == 0.0:
        return KpMax(k_p_ceiling, math.inf, disc, "unbounded")
    root = -2.0 * c / denom  # A > 0
    k = root * root
    if k > k_p_ceiling:
        return KpMax(k_p_ceiling, root, disc, "clamped_to_ceiling")
    if k < k_p_floor:
        return KpMax(k_p_floor, root, disc, "clamped_to_floor")
    return KpMax(k, root, disc, "ok")


def _check_k_p_clamps(xi_d: float, k_p_floor: float, k_p_ceiling: float) -> None:
    _check_xi(xi_d)
    if not (math.isfinite(k_p_floor) and k_p_floor >= 0.0):
        raise ValueError(f"k_p_floor must be finite and >= 0 [N m/rad], got {k_p_floor}")
    if math.isnan(k_p_ceiling) or k_p_ceiling < k_p_floor:
        raise ValueError(f"k_p_ceiling must be >= k_p_floor = {k_p_floor}, got {k_p_ceiling}")


KpMinStatus = Literal["ok", "springs_too_soft"]


class KpMin(NamedTuple):
    """Result of :func:`k_p_min_from_eigenvalue_bound` (eq. 24-27)."""

    k_p_min: float  # smallest scalar gain meeting the bound; inf when infeasible [N m/rad]
    link_stiffness_min_eig: float  # lambda_m of the link-side stiffness at k_p_min [N m/rad]
    status: KpMinStatus

    @property
    def feasible(self) -> bool:
        return self.status == "ok"


def k_p_min_from_eigenvalue_bound(
    alpha: float,
    s_m: ArrayLike,
    spring_stiffness: ArrayLike,
    w_k: ArrayLike,
    margin_n_m_per_rad: float = 0.0,
) -> KpMin:
    """Smallest scalar ``k_P,min`` keeping the closed loop positive definite (eq. 24-27, 7).

    Reading: taken literally, eq. (24)-(25) are vacuous: ``lambda_m(H(K_P)) = 0`` for
    every ``K_P`` (eq. 27 has a zero block) and ``lambda_m(K_T) = 0`` (eq. 26 is
    singular), so eq. (25) would give ``k_P,min = alpha`` whatever the springs. What
    eq. (7) is meant to ensure is a positive definite closed-loop stiffness with
    gravity, ``T_D - blockdiag(dtau_g/dq, 0)`` for all ``||dtau_g/dq|| <= alpha`` (eq.
    4). Gravity acts on the link block only, so (Schur complement on the positive
    definite motor block ``K_P + K``) this holds exactly when
    ``lambda_m(S_m^T diag(k_i k_P,i / (k_i + k_P,i)) S_m) >= alpha``, with
    ``K_P = k_P,min W_K`` distributed by eq. (23). The left side grows with the scalar
    gain, so it is found by bisection; the returned value meets the bound (the
    bisection's upper end). It cannot exceed ``lambda_m(S_m^T K S_m)`` over drives with
    non-zero weight: if ``alpha`` does, no gain helps ("springs_too_soft", inf).

    Args:
        alpha: gravity-stiffness bound of eq. (4) >= 0 [N m/rad].
        s_m: selection matrix (n, j).
        spring_stiffness: ``K``, (n,) or diagonal (n, n) [N m/rad].
        w_k: distribution ``W_K`` (n,) from :func:`stiffness_weights`, entries >= 0.
        margin_n_m_per_rad: extra stiffness >= 0 required beyond ``alpha`` [N m/rad].
    """
    if not (math.isfinite(alpha) and alpha >= 0.0):
        raise ValueError(f"alpha must be finite and >= 0 [N m/rad], got {alpha}")
    if not (math.isfinite(margin_n_m_per_rad) and margin_n_m_per_rad >= 0.0):
        raise ValueError(
            f"margin_n_m_per_rad must be finite and >= 0 [N m/rad], got {margin_n_m_per_rad}"
        )
    s = np.asarray(s_m, dtype=float)
    n = s.shape[0]
    w = _diag_vector("w_k", w_k, n)
    if np.any(w < 0.0):
        raise ValueError(f"w_k entries must be >= 0, got {w}")
    k = _diag_vector("spring_stiffness", spring_stiffness, n)
    required = alpha + margin_n_m_per_rad

    def lam(scale: float) -> float:
        return min_eigenvalue(link_side_stiffness(s, k, scale * w))

    if required == 0.0:
        return KpMin(0.0, lam(0.0), "ok")
    ceiling = min_eigenvalue(s.T @ np.diag(np.where(w > 0.0, k, 0.0)) @ s)
    if ceiling <= required:
        return KpMin(math.inf, ceiling, "springs_too_soft")
    lo, hi = 0.0, max(required, 1.0)
    for _ in range(_MAX_DOUBLINGS):
        if lam(hi) >= required:
            break
        lo, hi = hi, 2.0 * hi
    else:  # the bound is reachable only in the limit of round-off: treat as infeasible
        return KpMin(math.inf, ceiling, "springs_too_soft")
    while hi - lo > K_P_MIN_RTOL * hi:
        mid = 0.5 * (lo + hi)
        if lam(mid) >= required:
            hi = mid
        else:
            lo = mid
    return KpMin(hi, lam(hi), "ok")


def stiffness_weights(
    tau_g: ArrayLike,
    s_m: ArrayLike,
    min_weight: float = DEFAULT_MIN_WEIGHT,
) -> FloatArray:
    """Gravity-based stiffness distribution ``W_K`` of eq. (23), as its diagonal (n,).

    Reading (READINGS.md): ``w_k = S_m [tau_ga, tau_gk, tau_gh]^T / tau_gT`` and
    ``W_K = diag(w_k / ||w_k||)``. ``tau_gT`` is taken as the total magnitude
    ``sum |tau_g,i|`` (a signed sum can vanish or flip signs; weights are gain shares,
    so magnitudes), which the normalisation then cancels. Each weight is floored at
    ``min_weight`` times the largest (a joint with no gravity torque would otherwise
    get no stiffness at all) and the result renormalised to unit Euclidean norm. Zero
    gravity torques (0 / 0) give uniform weights.

    Args:
        tau_g: gravity torques ``[ankle, knee, hip]`` of the reduction, (j,) [N m].
        s_m: selection matrix (n, j).
        min_weight: floor relative to the largest weight, in [0, 1].
    """
    if not (math.isfinite(min_weight) and 0.0 <= min_weight <= 1.0):
        raise ValueError(f"min_weight must lie in [0, 1], got {min_weight}")
    s = np.asarray(s_m, dtype=float)
    g = np.abs(_diag_vector("tau_g", tau_g, s.shape[1]))
    total = float(np.sum(g))  # tau_gT
    n = s.shape[0]
    if total <= ZERO_TORQUE_N_M:
        return np.full(n, 1.0 / math.sqrt(n))
    w = np.abs(s) @ (g / total)  # (n,)
    w = np.maximum(w, min_weight * float(np.max(w)))
    return w / float(np.linalg.norm(w))  # (n,), unit norm


def damping_weights(motor_inertia: ArrayLike, k_p: ArrayLike) -> FloatArray:
    """Damping distribution ``W_D = sqrt(J K_P) / sqrt(||J K_P||)`` of eq. (28), diagonal (n,).

    Reading: ``J`` and ``K_P`` are diagonal, the square root is entrywise and ``||.||``
    the operator norm (eq. 4's), so the largest weight is 1 and drive ``i`` gets a share
    proportional to its critical damping ``sqrt(J_i k_P,i)``.

    Reference implementation (not called by the scheme's loop, which damps like the
    fixed-gain baselines, ``K_D = 2 zeta sqrt(J (K_P + K))``, ``fixed_gain.rotor_damping``):
    ``tests/balance`` checks that the two coincide without springs for a distribution whose
    largest weight is 1.

    Args:
        motor_inertia: ``J``, (n,) or diagonal (n, n) [kg m^2].
        k_p: ``K_P``, (n,) or diagonal (n, n), not all zero [N m/rad].
    """
    jm = _inertia_diag(motor_inertia)
    kp = _diag_vector("k_p", k_p, jm.shape[0])
    if np.any(kp < 0.0):
        raise ValueError(f"k_p entries must be >= 0 [N m/rad], got {kp}")
    prod = jm * kp  # (n,)
    top = float(np.max(prod))
    if top <= 0.0:
        raise ValueError("k_p must have a positive entry for W_D (eq. 28)")
    return np.sqrt(prod) / math.sqrt(top)  # (n,)


def k_d_max(k_p_max: float, motor_inertia: ArrayLike, xi_d: float = 1.0) -> float:
    """Saturation damping ``k_D,max = 2 xi_d sqrt(||J|| k_P,max)`` of eq. (20) [N m s/rad].

    Reference implementation (not called by the scheme's loop): see :func:`damping_weights`.
    """
    _check_xi(xi_d)
    if not (math.isfinite(k_p_max) and k_p_max >= 0.0):
        raise ValueError(f"k_p_max must be finite and >= 0 [N m/rad], got {k_p_max}")
    return 2.0 * xi_d * math.sqrt(float(np.max(_inertia_diag(motor_inertia))) * k_p_max)


def k_d_min(k_p_min: float, motor_inertia: ArrayLike, xi_d: float = 1.0) -> float:
    """Damping ``k_D,min = 2 xi_d sqrt(lambda_min(J k_P,min))`` (eq. 29) [N m s/rad].

    Reference implementation (not called by the scheme's loop): see :func:`damping_weights`.
    """
    _check_xi(xi_d)
    if not (math.isfinite(k_p_min) and k_p_min >= 0.0):
        raise ValueError(f"k_p_min must be finite and >= 0 [N m/rad], got {k_p_min}")
    return 2.0 * xi_d * math.sqrt(float(np.min(_inertia_diag(motor_inertia))) * k_p_min)


class ImpedanceGains(NamedTuple):
    """Diagonal motor gains of eq. (5)."""

    k_p: FloatArray  # (n,) [N m/rad]
    k_d: FloatArray  # (n,) [N m s/rad]


def convergent_gains(
    k_p_max: float, w_k: ArrayLike, motor_inertia: ArrayLike, xi_d: float = 1.0
) -> ImpedanceGains:
    """Convergent-case gains: ``K_P = k_P,max W_K`` (eq. 23), ``K_D = k_D,max W_D`` (eq. 20, 28).

    Reference implementation (not called by the scheme's loop): see :func:`damping_weights`.
    """
    jm = _inertia_diag(motor_inertia)
    w = _diag_vector("w_k", w_k, jm.shape[0])
    kp = k_p_max * w  # (n,)
    return ImpedanceGains(kp, k_d_max(k_p_max, jm, xi_d) * damping_weights(jm, kp))


def divergent_gains(
    k_p_min: float, w_k: ArrayLike, motor_inertia: ArrayLike, xi_d: float = 1.0
) -> ImpedanceGains:
    """Divergent-case gains: ``K_P = k_P,min W_K`` (eq. 23, 25), ``K_D = k_D,min W_D`` (28, 29).

    Reference implementation (not called by the scheme's loop): see :func:`damping_weights`.
    """
    jm = _inertia_diag(motor_inertia)
    w = _diag_vector("w_k", w_k, jm.shape[0])
    kp = k_p_min * w  # (n,)
    return ImpedanceGains(kp, k_d_min(k_p_min, jm, xi_d) * damping_weights(jm, kp))


StiffnessBandStatus = Literal["ok", "saturation_below_stability_bound"]


class StiffnessBand(NamedTuple):
    """Scalar stiffness range the supervisor may use [N m/rad]."""

    low: float  # k_P,min
    high: float  # k_P,max, raised to low when saturation asks for less
    status: StiffnessBandStatus


def stiffness_band(k_p_min: float, k_p_max: float) -> StiffnessBand:
    """``[k_P,min, k_P,max]``; when ``k_P,max < k_P,min`` stability (eq. 7) wins over saturation.

    Reference implementation (not called by the scheme's loop, which clamps k_P,max at
    k_P,min in :func:`k_p_max_from_saturation`'s ``k_p_floor``): ``tests/balance`` checks
    that the two give the same k_P,max.
    """
    if not (k_p_min >= 0.0 and k_p_max >= 0.0):
        raise ValueError(f"k_p_min and k_p_max must be >= 0, got {k_p_min}, {k_p_max}")
    if k_p_max < k_p_min:
        return StiffnessBand(k_p_min, k_p_min, "saturation_below_stability_bound")
    return StiffnessBand(k_p_min, k_p_max, "ok")


def stiffness_may_rise(e_sgn: int, position_error: ArrayLike, tolerance_rad: float) -> bool:
    """Eq. (19) gate: stiffness may rise only while converging with a near-zero error.

    Raising ``K_P`` adds ``1/2 q_E^T dT_D q_E`` to ``V_T``, nothing when ``q_E = 0``
    (eq. 19). Reading: "zero" is ``||q_E|| <= tolerance_rad`` and the robot must be
    converging, ``E_SGN < 0`` (eq. 18, DESIGN.md).

    Args:
        e_sgn: ``E_SGN`` of eq. (18), in {-1, 0, 1}.
        position_error: motor position error, (n,) [rad].
        tolerance_rad: largest error norm counted as zero, >= 0 [rad].
    """
    if e_sgn not in (-1, 0, 1):
        raise ValueError(f"e_sgn must be -1, 0 or 1, got {e_sgn}")
    if not (math.isfinite(tolerance_rad) and tolerance_rad >= 0.0):
        raise ValueError(f"tolerance_rad must be finite and >= 0 [rad], got {tolerance_rad}")
    return e_sgn < 0 and _vector_norm("position_error", position_error) <= tolerance_rad


class StiffnessStep(NamedTuple):
    """Result of :func:`rate_limited_stiffness`."""

    k_p: FloatArray  # (n,) gains for the next step [N m/rad]
    injected_j: float  # 1/2 e^T (K_P,new - K_P,old) e over the raised entries [J]
    budget_j: float  # energy the step may inject: fraction * dt * dtheta^T (D + K_D) dtheta [J]
    scale: float  # share of the requested rise applied, in [0, 1]


def rate_limited_stiffness(
    k_p_now: ArrayLike,
    k_p_target: ArrayLike,
    motor_position_error: ArrayLike,
    motor_velocity: ArrayLike,
    motor_damping: ArrayLike,
    dt_s: float,
    rise_allowed: bool = True,
    dissipation_fraction: float = 1.0,
    allowance_j: float = 0.0,
) -> StiffnessStep:
    """Move ``K_P`` toward a target without breaking eq. (10).

    Derivation: only the motor block of ``T_D`` holds ``K_P`` (eq. 6), so
    ``1/2 q_E^T dT_D/dt q_E = 1/2 e^T dK_P/dt e`` with ``e = theta - theta_d``, and
    eq. (10) reads ``dtheta^T (D + K_D) dtheta >= 1/2 e^T dK_P/dt e``. Over one control
    step ``dt`` a gain change ``dK`` makes ``V_T`` jump by ``1/2 e^T dK e`` while the
    damping removes about ``dt dtheta^T (D + K_D) dtheta`` (eq. 9), so the rise is
    scaled (all raised entries by one factor, keeping the distribution) until
    ``1/2 e^T dK+ e <= fraction * dt * dtheta^T (D + K_D) dtheta + allowance_j``.
    Decreases remove energy and are applied in full (not credited to the budget).
    With ``rise_allowed=False`` (eq. 19 gate closed, :func:`stiffness_may_rise`) only
    decreases pass.

    Args:
        k_p_now: current diagonal gains, (n,) [N m/rad].
        k_p_target: requested diagonal gains, (n,) [N m/rad].
        motor_position_error: ``e = theta - theta_d``, (n,) [rad].
        motor_velocity: ``dtheta``, (n,) [rad/s].
        motor_damping: ``D + K_D``, diagonal (n,) >= 0 [N m s/rad].
        dt_s: control step > 0 [s].
        rise_allowed: eq. (19) gate.
        dissipation_fraction: share of the dissipation that may be re-injected, in [0, 1].
        allowance_j: extra energy the caller accepts per step >= 0 [J] (0: eq. 10 as is).
    """
    kp0 = _diag_vector("k_p_now", k_p_now)
    n = kp0.shape[0]
    kp1 = _diag_vector("k_p_target", k_p_target, n)
    e = _diag_vector("motor_position_error", motor_position_error, n)
    v = _diag_vector("motor_velocity", motor_velocity, n)
    damp = _diag_vector("motor_damping", motor_damping, n)
    if (kp0 < 0.0).any() or (kp1 < 0.0).any():
        raise ValueError("k_p_now and k_p_target must be >= 0 [N m/rad]")
    if (damp < 0.0).any():
        raise ValueError(f"motor_damping must be >= 0 [N m s/rad], got {damp}")
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f"dt_s must be finite and > 0 [s], got {dt_s}")
    if not (math.isfinite(dissipation_fraction) and 0.0 <= dissipation_fraction <= 1.0):
        raise ValueError(f"dissipation_fraction must lie in [0, 1], got {dissipation_fraction}")
    if not (math.isfinite(allowance_j) and allowance_j >= 0.0):
        raise ValueError(f"allowance_j must be finite and >= 0 [J], got {allowance_j}")
    delta = kp1 - kp0  # (n,)
    rise = np.maximum(delta, 0.0) if rise_allowed else np.zeros(n)  # (n,)
    fall = np.minimum(delta, 0.0)  # (n,)
    requested = 0.5 * float(rise @ (e * e))
    budget = dissipation_fraction * dt_s * float(v @ (damp * v)) + allowance_j
    scale = 1.0 if requested <= budget else budget / requested
    return StiffnessStep(kp0 + fall + scale * rise, scale * requested, budget, scale)
