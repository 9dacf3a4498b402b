"""The stiffness schedule of paper 003: the band, the eq. 19 gate and the eq. 10 limiter.

The scalar stiffness k of the six sagittal drives (ankle, knee, hip pitch of both legs,
S_m of eq. 1), distributed as K_P = k W_K (eq. 23); the leg roll/yaw drives keep the
nominal gain. The band [k_P,min, k_P,max]:
- k_P,min: eq. 7 in matrix form on the gravity Hessians (`k_p_min_static`, reading in
  docs/balance.md); eq. 24-25 as printed, with the norm bound alpha of eq. 4
  (`k_p_min_from_eigenvalue_bound`), is kept for the record (`k_scalar_min_norm_bound`);
- k_P,max: actuator saturation (eq. 20-22, `k_p_max_from_saturation`), clamped to the
  standing gain.
The supervisor's `Stiffness` picks the step: LOW drops to k_P,min at once (lowering never
injects energy, eq. 10); NOMINAL is the standing gain; RISING moves toward k_P,max only
while E_SGN < 0 and the position error is near zero (eq. 19, `stiffness_may_rise`), at
the rate eq. 10 allows (`rate_limited_stiffness`). Damping follows the gains: the
fixed-gain baselines' rotor damping 2 zeta sqrt(J (K_P + K)), of which eq. 20 and 28-29
give the sqrt(J K_P) part.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from optobal.balance.config import SchemeConfig
from optobal.balance.fixed_gain import DAMPING_RATIO, rotor_damping
from optobal.balance.impedance import (
    k_p_max_from_saturation,
    k_p_min_from_eigenvalue_bound,
    rate_limited_stiffness,
    stiffness_may_rise,
    stiffness_weights,
)
from optobal.balance.lyapunov import (
    double_support_selection,
    gravity_stiffness_bound,
    link_side_stiffness,
)
from optobal.balance.supervisor import Stiffness
from optobal.errors import ConfigError
from optobal.model.reduction import DRIVE_INDEX, DoubleSupport
from optobal.robots import coman
from optobal.sim.state import RobotState

N_SEA = len(coman.SEA_JOINTS)


def k_p_min_static(
    hessians: list[NDArray[np.float64]],
    s_m: NDArray[np.float64],
    k_spring: NDArray[np.float64],
    w_k: NDArray[np.float64],
    margin: float,
    k_hi: float = 1e5,
) -> float:
    """Smallest scalar k with lambda_m(S_m^T diag(K k w / (K + k w)) S_m + d^2U/dq^2) >= margin
    at every sampled posture (eq. 7 in matrix form; bisection, the result meets the bound).

    Reading (docs/balance.md): eq. 7 asks the closed-loop stiffness, springs in series with
    the position loops and gravity's destabilising Hessian, to stay positive definite. The
    norm bound alpha applies the worst gravity stiffness (~213 N m/rad, the ankle mode) to
    every direction; with W_K's gravity shares (hip 0.07) that needs k_P,min above the
    standing gains and leaves nothing to lower. The Hessians themselves are known from the
    model, so the condition is applied as it is.
    """

    stack = np.stack([np.asarray(h, dtype=float) for h in hessians])  # (n, j, j)

    def worst(k: float) -> float:
        # min over postures of min_eigenvalue(k_link + h), all postures in one LAPACK call
        a = link_side_stiffness(s_m, k_spring, k * w_k)[None] + stack
        return float(np.linalg.eigvalsh(0.5 * (a + a.transpose(0, 2, 1)))[:, 0].min())

    if worst(k_hi) < margin:
        return math.inf
    lo, hi = 0.0, k_hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if worst(mid) >= margin else (mid, hi)
    return hi


def _k_p_min_bounds(
    hessians: list[NDArray[np.float64]],
    alpha: float,
    s_m: NDArray[np.float64],
    k_drive: NDArray[np.float64],
    w_k: NDArray[np.float64],
    margin_fraction: float,
) -> tuple[float, float]:
    """(k_P,min of the norm bound alpha (eq. 24-25), k_P,min of the Hessians with the margin
    `margin_fraction` alpha (`k_p_min_static`)), memoised per process on the values: ~7 ms
    of bisection, the same for every run of a sweep worker."""
    return _k_p_min_bounds_of(
        tuple(_frozen(h) for h in hessians),
        float(alpha),
        _frozen(s_m),
        _frozen(k_drive),
        _frozen(w_k),
        float(margin_fraction),
    )


def _frozen(a: NDArray[np.float64]) -> tuple:
    """An array as nested tuples of its floats: hashable, and exact back through np.array."""
    a = np.asarray(a, dtype=np.float64)
    return tuple(_frozen(row) for row in a) if a.ndim > 1 else tuple(a.tolist())


@lru_cache(maxsize=8)
def _k_p_min_bounds_of(
    hessians: tuple, alpha: float, s_m: tuple, k_drive: tuple, w_k: tuple, margin_fraction: float
) -> tuple[float, float]:
    h = [np.array(x) for x in hessians]
    s, k, w = np.array(s_m), np.array(k_drive), np.array(w_k)
    return (
        k_p_min_from_eigenvalue_bound(alpha, s, k, w).k_p_min,
        k_p_min_static(h, s, k, w, margin_fraction * alpha),
    )


class Gains(NamedTuple):
    """What one scalar stiffness k implies for the 12 leg SEAs (SEA_JOINTS order)."""

    k_p: NDArray[np.float64]  # (12,) K_P: k W_K on the sagittal drives, nominal elsewhere
    k_d: NDArray[np.float64]  # (12,) K_D = 2 zeta sqrt(J (K_P + K)) (`rotor_damping`)
    drive_damping: NDArray[np.float64]  # (6,) D + K_D on the sagittal drives
    drive_k_p: NDArray[np.float64]  # (6,) K_P on the sagittal drives
    drive_k_p_mean: float  # their mean (telemetry, gain log)


class StiffnessSchedule:
    """The band of the robot standing in `ds`, and the scalar stiffness within it."""

    def __init__(
        self,
        config: SchemeConfig,
        ds: DoubleSupport,
        k_spring: NDArray[np.float64],
        energy_deadband_j: float,
    ) -> None:
        c = config
        self.config = c
        self.k_spring = k_spring  # (12,) K of the SEA springs [N m/rad]
        s_m = double_support_selection()
        ranges = (c.alpha_lean_range_rad, c.alpha_knee_range_rad)
        hessians = list(ds.sampled_gravity_stiffness(*ranges))
        self.alpha = gravity_stiffness_bound(hessians)  # eq. 4 over the operating range
        tau_r = ds.reduced_gravity(ds.home_reduced())
        self.w_k = stiffness_weights(tau_r, s_m)  # (6,) unit norm, drive order
        self.k_scalar_nominal = c.k_p_nominal / float(np.max(self.w_k))
        self.k_scalar_ceiling = c.k_p_ceiling / float(np.max(self.w_k))
        # eq. 24-25 as printed (norm bound), kept for the record: infeasible below nominal
        self.k_scalar_min_norm_bound, k_min = _k_p_min_bounds(
            hessians, self.alpha, s_m, k_spring[DRIVE_INDEX], self.w_k, c.stiffness_margin_fraction
        )
        if not math.isfinite(k_min):
            raise ConfigError(
                f"k_P,min infeasible: gravity stiffness (alpha {self.alpha:.0f} N m/rad) exceeds "
                "what the SEA springs can hold"
            )
        self.k_scalar_min = min(k_min, self.k_scalar_nominal)
        # Eq. 19 asks for a zero error before stiffening; a residual error e injects
        # 1/2 e^T dK e. Accept per tick a tenth of the energy monitor's deadband: an
        # injection E_SGN cannot see, and mJ against the joules of an impact.
        self.rise_allowance_j = 0.1 * energy_deadband_j
        # constant inputs of eq. 20-22: the drives' torque limits and rotor inertias
        self._tau_max = np.array([coman.torque_limit(coman.SEA_JOINTS[i]) for i in DRIVE_INDEX])
        self._rotor_inertia = np.full(len(DRIVE_INDEX), coman.ROTOR_INERTIA)
        self.k_scalar = self.k_scalar_nominal
        self.gains = self._gains(self.k_scalar)
        #: when the stiffness first dropped to k_P,min (eq. 24-25) [s]; NaN: never
        self.k_min_reached_s = math.nan

    @property
    def restored(self) -> bool:
        """Back at the standing stiffness (k_P,max at rest is the ceiling)."""
        return self.k_scalar >= 0.98 * self.k_scalar_ceiling

    def update(
        self,
        stiffness: Stiffness,
        settled: bool,
        state: RobotState,
        theta_d: NDArray[np.float64],
        tau_hold: NDArray[np.float64],
        last_e_sgn: int,
    ) -> bool:
        """One tick of the schedule at `state` for the reference theta_d, tau_hold (12,) and the
        last non-zero E_SGN; True when the gains changed (a new `gains`)."""
        if stiffness is Stiffness.LOW:
            k = self.k_scalar_min  # lowering never injects energy (eq. 10)
            if math.isnan(self.k_min_reached_s):
                self.k_min_reached_s = state.time_s
        elif stiffness is Stiffness.NOMINAL:
            k = max(self.k_scalar, self.k_scalar_min) if settled else self.k_scalar_nominal
        else:  # RISING toward k_P,max, gated by eq. 19 and rate limited by eq. 10
            k = self._rise(state, theta_d, tau_hold, last_e_sgn)
        if k == self.k_scalar:  # the same scalar keeps the same gains
            return False
        self.k_scalar = k
        self.gains = self._gains(k)
        return True

    def rise_target(
        self,
        position_error: NDArray[np.float64],
        dtheta: NDArray[np.float64],
        hold: NDArray[np.float64],
    ) -> float:
        """k_P,max from actuator saturation (eq. 20-22), clamped to [k_P,min, ceiling].

        With motor-side gravity compensation eq. 5 is tau_m = K_P (theta_d - theta) +
        tau_hold - K_D dtheta exactly (theta_d = q_d + K^-1 tau_hold), so eq. 21 is taken
        with q_E = theta_d - theta (`position_error` (6,), either sign: only its norm counts)
        and u_gc = tau_hold (`hold` (6,) on the drives): then u_gc does not depend on K_P
        and the quadratic of eq. 22 is exact.
        """
        return k_p_max_from_saturation(
            position_error,
            dtheta,
            hold,
            self._tau_max,
            self._rotor_inertia,
            self.config.xi_d,
            k_p_floor=self.k_scalar_min,
            k_p_ceiling=self.k_scalar_ceiling,
        ).k_p_max

    def _rise(
        self,
        state: RobotState,
        theta_d: NDArray[np.float64],
        tau_hold: NDArray[np.float64],
        last_e_sgn: int,
    ) -> float:
        """The next k while RISING; a non-finite state raises (`stiffness_may_rise`,
        `rate_limited_stiffness`)."""
        c = self.config
        idx = DRIVE_INDEX
        e = state.theta[idx] - theta_d[idx]  # -q_E: the same norm
        dtheta = state.dtheta[idx]
        allowed = stiffness_may_rise(last_e_sgn, e, c.rise_tolerance_rad)
        target = self.rise_target(e, dtheta, tau_hold[idx])
        step = rate_limited_stiffness(
            self.gains.drive_k_p,
            target * self.w_k,
            e,
            dtheta,
            self.gains.drive_damping,
            c.tick_s,
            rise_allowed=allowed,
            allowance_j=self.rise_allowance_j,
        )
        return float((step.k_p / self.w_k).max())

    def _gains(self, k_scalar: float) -> Gains:
        k_p = np.full(N_SEA, self.config.k_p_nominal)
        k_p[DRIVE_INDEX] = k_scalar * self.w_k
        k_d = rotor_damping(k_p, self.k_spring, DAMPING_RATIO)
        drive_k_p = k_p[DRIVE_INDEX]
        return Gains(
            k_p,
            k_d,
            coman.ROTOR_DAMPING + k_d[DRIVE_INDEX],
            drive_k_p,
            float(drive_k_p.sum()) / drive_k_p.size,  # np.mean's reduction
        )
