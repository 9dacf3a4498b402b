"""Optical impedance balancing (paper 003) as a `BalanceController`: vision, oracle, blind.

The supervisor (`supervisor.py`) decides the mode; this module turns modes into SEA
references: the lean posture from the elastic-collision velocity of eq. 12-14 (in
capture-point form, `_plan_lean`) approached along a LIPM-shaped reference, the
stiffness band [k_P,min, k_P,max] (eq. 20-27) distributed by W_K (eq. 23) and damping by
W_D (eq. 28-29), the Lyapunov energy V_T (eq. 8) and its sign E_SGN (eq. 18), and the
stiffness-rise gate (eq. 19) with the eq. 10 rate limit.

Reduction: the six sagittal drives (ankle, knee, hip pitch of both legs, S_m of eq. 1)
are scheduled; the leg roll/yaw drives keep the nominal stiffness.

V_T is evaluated for the whole robot, as the energy of the closed loop of eq. 1, 2, 5:
H = T + U_g + sum 1/2 K (theta - q)^2 + sum 1/2 K_P (theta - theta_d)^2 - tau_hold . theta,
whose rate is -(D + K_D) dtheta^2 - link friction + external power: for the 3-DoF
reduction this is eq. 8 up to a constant (U_g expanded about q_d, eq. 8's linear term).
Changes of the reference or of K_P move H by definition: those jumps, evaluated at the
present state, are booked into the previous sample (re-referencing), so E_SGN sees only
the dynamics; a gain rise is also charged by eq. 10's rate limit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from optobal.balance.fixed_gain import DAMPING_RATIO, K_P_HIGH, rotor_damping
from optobal.balance.impact import predict_impact
from optobal.balance.impedance import (
    k_p_max_from_norms,
    k_p_max_from_saturation,
    k_p_min_from_eigenvalue_bound,
    rate_limited_stiffness,
    stiffness_may_rise,
    stiffness_weights,
)
from optobal.balance.lyapunov import (
    double_support_selection,
    energy_sign,
    gravity_stiffness_bound,
    link_side_stiffness,
)
from optobal.balance.supervisor import (
    Mode,
    Posture,
    Stiffness,
    Supervisor,
    SupervisorConfig,
    Threat,
)
from optobal.control.base import BalanceController, ImpactGeometry, ObjectModel
from optobal.control.sea import JointReference, spring_equilibrium_theta
from optobal.errors import ConfigError
from optobal.model import RobotModel
from optobal.model.reduction import DRIVE_INDEX, DoubleSupport
from optobal.robots import coman
from optobal.sim.state import RobotState
from perception.prediction import threat as path_threat
from perception.prediction import time_to_plane_model
from perception.tracker import BallEstimate

N_SEA = len(coman.SEA_JOINTS)


@dataclass(frozen=True)
class SchemeConfig:
    """Parameters of the scheme (SI units)."""

    #: Stiffest sagittal drive when standing and leaning [N m/rad]: the fixed-high gain, so
    #: the vision robot stands exactly as stiff as the fixed-high baseline until it leans.
    k_p_nominal: float = K_P_HIGH
    #: Upper clamp of k_P,max (eq. 20-22, which is unbounded at zero error) [N m/rad].
    k_p_ceiling: float = K_P_HIGH
    #: Keep the leaned CoM this far inside the toe edge [m] (2 cm of the 13 cm toe). Only a
    #: strong predicted impact asks for the full lean (`_plan_lean`): along the LIPM-shaped
    #: reference the closed loop of eq. 5 on the SEAs overshoots a lean by ~60 % (measured
    #: standing: 1.7 cm for 3 cm, 3.2 cm for 5 cm, over the toe for 6.5 cm; the sway mode is
    #: damped only through the springs, raising K_D does not help), and only the impact it
    #: braces for stops it.
    lean_margin_m: float = 0.02
    #: The post-impact capture point must stay this far inside the back edge [m].
    capture_margin_m: float = 0.02
    #: CoP offset behind the start that the lean reference asks for while it accelerates the
    #: CoM toward the ball [m] (`lipm_lean_fraction`): the start CoP is at the polygon centre,
    #: 10 cm ahead of the heel; 9 cm, 1 cm inside the heel, is the fastest lean the support
    #: allows (vision leaves ~0.35 s between the first estimate and the impact).
    lean_push_m: float = 0.09
    #: Damping ratio xi_d of eq. 20 and 29 (1 in the convergent case).
    xi_d: float = 1.0
    #: "Position error equal to zero" of eq. 19: ||theta - theta_d|| over the six sagittal
    #: drives [rad]. 0.02 rad is ~1 cm of CoM, the lean tolerance; after an impact the feet
    #: may have slid and the soft hip drives keep a residual of ~0.01 rad. What a rise at that
    #: error injects is bounded per tick by the eq. 10 limiter (`rise_allowance_j`).
    rise_tolerance_rad: float = 0.02
    #: A path within this distance of the CoM axis reaches the robot [m]: the ball centre
    #: is 0.2 m from it at contact (torso half-depth 0.07 + radius 0.1 + pelvis offset).
    threat_radius_m: float = 0.35
    #: How far ahead the threat test looks [s].
    threat_horizon_s: float = 2.0
    #: Effective stiffness at the impact point, K_s of eq. 12 [N/m]: a half-sine contact of
    #: the 6 kg ball lasting t_c ~ 20 ms (MuJoCo's pelvis contact, solref 0.005 s) has
    #: K_s = m (pi / t_c)^2 = 1.5e5 N/m. Only the printed eq. 14 (telemetry) uses it: it
    #: saturates at the polygon edge for any such value (docs/balance.md).
    impact_stiffness_n_per_m: float = 1.5e5
    #: k_P,min keeps the closed-loop stiffness's smallest eigenvalue this fraction of alpha
    #: above zero (eq. 7 in matrix form): 10 % covers the foot and contact compliance the
    #: rigid-sole model of the Hessian leaves out.
    stiffness_margin_fraction: float = 0.1
    #: Supervisor tick and energy sample period [s].
    tick_s: float = 0.005
    energy_period_s: float = 0.01
    #: Operating range of alpha (eq. 4): sagittal lean d and knee offset [rad].
    alpha_lean_range_rad: tuple[float, float] = (-0.15, 0.35)
    alpha_knee_range_rad: tuple[float, float] = (-0.1, 0.1)

    def __post_init__(self) -> None:
        for name in (
            "k_p_nominal",
            "k_p_ceiling",
            "lean_margin_m",
            "xi_d",
            "stiffness_margin_fraction",
            "rise_tolerance_rad",
            "threat_radius_m",
            "threat_horizon_s",
            "impact_stiffness_n_per_m",
            "tick_s",
            "energy_period_s",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"SchemeConfig.{name}={value!r}: must be finite and > 0")


TresLookup = Callable[[NDArray[np.float64]], float]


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


def lipm_lean_fraction(t_s: float, distance_m: float, omega: float, push_m: float) -> float:
    """Share s in [0, 1] of a lean of `distance_m` that the CoM reference has covered `t_s`
    after the trigger: the time-optimal shape of the linear inverted pendulum with a bounded
    CoP (x'' = omega^2 (x - p)).

    Phase 1 puts the CoP `push_m` behind the start (x = push (cosh(omega t) - 1)), so the
    capture point x + x'/omega runs toward the target; when it gets there (t1 =
    ln(1 + D / push) / omega) phase 2 holds the CoP under the target and the CoM converges
    to it (x = D + (x1 - D) e^(-omega (t - t1))) without overshoot. Measured standing, a
    step of the reference instead throws the CoM over the toe for a 5 cm lean.
    """
    if t_s <= 0.0 or distance_m <= 0.0:
        return 0.0
    t1 = math.log(1.0 + distance_m / push_m) / omega
    if t_s <= t1:
        x = push_m * (math.cosh(omega * t_s) - 1.0)
    else:
        x1 = push_m * (math.cosh(omega * t1) - 1.0)
        x = distance_m + (x1 - distance_m) * math.exp(-omega * (t_s - t1))
    return min(max(x / distance_m, 0.0), 1.0)


def lean_error(state: RobotState, target_xy: NDArray[np.float64]) -> float:
    """max(|CoM - target|, |capture point - target|) on the ground [m]; the capture point
    x + v / omega, omega = sqrt(g / z_CoM) (LIPM), says where the CoM would come to rest."""
    omega = math.sqrt(9.81 / max(float(state.com[2]), 1e-3))
    com = state.com[:2]
    cp = com + state.com_velocity[:2] / omega
    return float(max(np.linalg.norm(com - target_xy), np.linalg.norm(cp - target_xy)))


class _GainTerms(NamedTuple):
    """`OpticalImpedanceController._gain_terms`: what one gains array K_P implies."""

    k_p: NDArray[np.float64]  # (12,) the array itself
    k_d: NDArray[np.float64]  # (12,) K_D of `_damping`
    drive_damping: NDArray[np.float64]  # (6,) D + K_D on the sagittal drives
    drive_k_p: NDArray[np.float64]  # (6,) K_P on the sagittal drives
    drive_k_p_mean: float  # their mean (telemetry, gain log)


@dataclass
class Telemetry:
    mode: str = "idle"
    k_p_sagittal_mean: float = 0.0
    v_t_j: float = 0.0
    e_sgn: int = 0
    lean_target_x: float = math.nan
    eq14_target_x: float = math.nan
    t_b_s: float = math.nan


class OpticalImpedanceController(BalanceController):
    """Paper 003's scheme. vision/oracle differ only in where estimates come from (the
    runner feeds `observe`); blind gets none."""

    def __init__(
        self,
        name: str,
        vision: bool,
        t_res: TresLookup | None = None,
        config: SchemeConfig | None = None,
        supervisor_config: SupervisorConfig | None = None,
    ) -> None:
        self.name = name
        self.vision = vision
        self.config = config or SchemeConfig()
        self.supervisor = Supervisor(supervisor_config or SupervisorConfig(), vision=vision)
        if vision and t_res is None:
            raise ConfigError(f"controller {name!r} needs a t_res calibration (see `calibrate`)")
        self._t_res = t_res
        self.geometry: ImpactGeometry | None = None
        self.object: ObjectModel | None = None
        self.telemetry_now = Telemetry()
        self.gain_log: list[tuple[float, str, float]] = []  # (time, mode, mean sagittal K_P)
        self.lean_target_xy: NDArray[np.float64] | None = None
        self._lean_posture = None
        self._lean_start_s: float | None = None
        self._forced_lean: NDArray[np.float64] | None = None

    # --- setup ------------------------------------------------------------------------
    @property
    def uses_ball_estimates(self) -> bool:
        """`BallAwareController`: vision and oracle take estimates, blind does not."""
        return self.vision

    def configure(self, geometry: ImpactGeometry, obj: ObjectModel) -> None:
        self.geometry, self.object = geometry, obj

    def reset(self, state: RobotState, model: RobotModel) -> NDArray[np.float64]:
        c = self.config
        self.model = model
        self.ds = DoubleSupport(model, state.q, state.base_position, state.base_quat_wxyz)
        self.k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
        self.s_m = double_support_selection()
        hessians = list(
            self.ds.sampled_gravity_stiffness(c.alpha_lean_range_rad, c.alpha_knee_range_rad)
        )
        self.alpha = gravity_stiffness_bound(hessians)  # eq. 4 over the operating range
        tau_r = self.ds.reduced_gravity(self.ds.home_reduced())
        self.w_k = stiffness_weights(tau_r, self.s_m)  # (6,) unit norm, drive order
        k_drive = self.k_spring[DRIVE_INDEX]
        self.k_scalar_nominal = c.k_p_nominal / float(np.max(self.w_k))
        self.k_scalar_ceiling = c.k_p_ceiling / float(np.max(self.w_k))
        # eq. 24-25 as printed (norm bound), kept for the record: infeasible below nominal
        self.k_scalar_min_norm_bound, k_min = _k_p_min_bounds(
            hessians, self.alpha, self.s_m, k_drive, self.w_k, c.stiffness_margin_fraction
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
        self.rise_allowance_j = 0.1 * self.supervisor.config.energy_deadband_j
        self.k_scalar = self.k_scalar_nominal
        self._k_p = self._gains(self.k_scalar)
        self._k_p_scalar = self.k_scalar  # the scalar `_k_p` was made from
        self._gain_terms_now: _GainTerms | None = None  # `_gain_terms` of `_k_p`
        self._ref_now: JointReference | None = None  # `_reference`'s last reference
        self._hold_drive_now: tuple | None = None  # `_hold_drive` of `_tau_hold`
        # constant inputs of eq. 20-22 (`_k_rise_target`)
        self._tau_max_drive = np.array(
            [coman.torque_limit(coman.SEA_JOINTS[i]) for i in DRIVE_INDEX]
        )
        self._rotor_inertia_drive = np.full(len(DRIVE_INDEX), coman.ROTOR_INERTIA)
        self._tau_max_norm = float(np.linalg.norm(self._tau_max_drive))  # ||tau_m||
        self._rotor_inertia_norm = float(self._rotor_inertia_drive.max())  # ||J||, diagonal
        self._v_prev: float | None = None
        #: when the stiffness first dropped to k_P,min (eq. 24-25) [s]; NaN: never
        self.k_min_reached_s = math.nan
        self._set_reference(self.ds.home, state)
        self._next_tick = -math.inf
        self._next_energy = -math.inf
        self._last_e_sgn = -1
        return self._tau_hold

    def _gains(self, k_scalar: float) -> NDArray[np.float64]:
        k_p = np.full(N_SEA, self.config.k_p_nominal)
        k_p[DRIVE_INDEX] = k_scalar * self.w_k
        return k_p

    def _hold(self, posture) -> NDArray[np.float64]:
        return self.model.contact_consistent_gravity(posture.q_pin)[:N_SEA]

    def _set_reference(self, posture, state: RobotState, lean_start_s: float | None = None) -> None:
        """Reference = `posture` (feet at home), gravity compensated there (eq. 5). A lean
        posture is approached along `lipm_lean_fraction` from `lean_start_s` on."""
        self._posture = posture
        self._lean_start_s = lean_start_s
        if lean_start_s is not None:
            self._lean_hold = self._hold(posture)
            self._home_hold = self._hold(self.ds.home)
            self._lean_distance = float(np.linalg.norm(self.lean_target_xy - self.ds.home.com[:2]))
            self._apply_reference(self.ds.home.q_sea, self._home_hold, state)
        else:
            self._apply_reference(posture.q_sea.copy(), self._hold(posture), state)

    def _follow_lean(self, state: RobotState) -> None:
        """Move the reference along the LIPM lean profile (every tick while leaning)."""
        omega = math.sqrt(9.81 / float(self.ds.home.com[2]))
        s = lipm_lean_fraction(
            state.time_s - self._lean_start_s, self._lean_distance, omega, self.config.lean_push_m
        )
        home, lean = self.ds.home, self._posture
        self._apply_reference(
            home.q_sea + s * (lean.q_sea - home.q_sea),
            self._home_hold + s * (self._lean_hold - self._home_hold),
            state,
        )

    def _apply_reference(self, q_d, tau_hold, state: RobotState | None) -> None:
        """Set q_d and the hold torques; V_T is re-referenced (not restarted): its jump from
        the new reference, at the present state, is booked so E_SGN sees only the dynamics."""
        before = self._energy(state) if (state is not None and self._v_prev is not None) else None
        self._q_d = np.asarray(q_d, dtype=np.float64)
        self._tau_hold = np.asarray(tau_hold, dtype=np.float64)
        self._theta_d = spring_equilibrium_theta(self._q_d, self._tau_hold, self.k_spring)
        if before is not None:
            self._v_prev += self._energy(state) - before

    # --- inputs -----------------------------------------------------------------------
    def observe(self, time_s: float, estimate: BallEstimate | None, state: RobotState) -> None:
        """A ball estimate delivered at `time_s` (after the perception latency), with the
        robot's state at that moment."""
        self._see(state)
        if not self.vision or self.geometry is None:
            return
        if estimate is None:
            self.supervisor.on_threat(time_s, None)
            return
        if not self.supervisor.predicts:  # after the impact: no prediction needed
            self.telemetry_now.t_b_s = math.inf
            self.supervisor.on_threat(time_s, Threat(math.inf, math.inf, False))
            return
        g = self.geometry
        reaches = path_threat(
            estimate, self._com_now, self.config.threat_radius_m, self.config.threat_horizon_s
        )
        # eq. 15 with the estimator's own motion model (constant acceleration, or the
        # tracked pendulum for the 'pendulum' estimator)
        crossing = time_to_plane_model(estimate, g.contact_plane_point, g.direction)
        t_b = math.inf
        if crossing is not None:
            # from now, not from the stamp; a crossing predicted inside the latency (the
            # ball reaches the plane before its estimate arrives) is an impact now: 0
            t_b = max(0.0, crossing.time_s - (time_s - estimate.stamp_s))
        if self.supervisor.mode in (Mode.IDLE, Mode.TRACKING):
            self._plan_lean(estimate, crossing)
        t_res = (
            self._t_res(self.lean_target_xy - self.ds.home.com[:2])
            if (self.lean_target_xy is not None and self._t_res is not None)
            else math.inf
        )
        self.telemetry_now.t_b_s = t_b
        before = self.supervisor.mode
        self.supervisor.on_threat(
            time_s, Threat(t_b, t_res, bool(reaches and crossing is not None))
        )
        if before is not Mode.LEANING and self.supervisor.mode is Mode.LEANING:
            self._set_reference(self._lean_posture, self._state_now, lean_start_s=time_s)

    def _plan_lean(self, estimate: BallEstimate, crossing) -> None:
        """The CoM target along the approach from the predicted impact (eq. 12-14 reading).

        Eq. 12-14 as printed (kept in telemetry as `eq14_target`) saturate at the polygon edge
        for any realistic K_s: a ~20 ms contact gives a_CoM of tens of m/s^2, so the lean would
        not depend on the impact, and a full lean that no impact stops throws this robot over
        its toes (see `lean_margin_m`). The target is therefore taken in the capture-point form
        of the same LIPM balance condition: after the impact the CoM velocity changes by the
        elastic-collision value dv = 2 m_o v / (m_o + M) (as eq. 12-14 assume), which moves
        the capture point back by dv / omega; the lean puts the CoM far enough toward the ball
        that this capture point stays `capture_margin_m` inside the back edge:
        x_CoM >= back + margin + dv / omega, never behind the balanced posture and at most
        `lean_margin_m` from the front edge.
        """
        assert self.geometry is not None and self.object is not None
        c = self.config
        d = self.geometry.direction
        speed = float(max(0.0, -(crossing.velocity @ d))) if crossing is not None else 0.0
        accel = float(max(0.0, -(estimate.acceleration @ d)))
        home = self.ds.home.com
        polygon = self._polygon_now @ d[:2]
        back, front = float(polygon.min()), float(polygon.max())
        pred = predict_impact(
            self.object.mass_kg,
            speed,
            accel,
            self.model.total_mass,
            c.impact_stiffness_n_per_m,
            float(self._cop_now[:2] @ d[:2]),
            float(home[2]),
            (back, front),
            c.lean_margin_m,
        )
        omega = math.sqrt(9.81 / float(home[2]))
        along_home = float(home[:2] @ d[:2])
        needed = back + c.capture_margin_m + pred.com_velocity_mps / omega
        x_target = min(max(needed, along_home), front - c.lean_margin_m)
        target = home[:2] + (x_target - along_home) * d[:2]
        if self.lean_target_xy is None or np.linalg.norm(target - self.lean_target_xy) > 2e-3:
            self.lean_target_xy = target
            self._lean_posture = self.ds.lean_posture(target)
        self.telemetry_now.lean_target_x = float(target[0])
        self.telemetry_now.eq14_target_x = float(home[0] + (pred.target.x_com - along_home) * d[0])

    def force_lean(self, target_xy: NDArray[np.float64], state: RobotState) -> None:
        """Calibration: lean now toward `target_xy` with the nominal gains."""
        self.lean_target_xy = np.asarray(target_xy, dtype=np.float64)
        self._forced_lean = self.lean_target_xy
        self._lean_posture = self.ds.lean_posture(self.lean_target_xy)
        self._set_reference(self._lean_posture, state, lean_start_s=state.time_s)

    # --- the control step ---------------------------------------------------------------
    def _energy(self, state: RobotState) -> float:
        """H of the module docstring [J]."""
        e = state.theta - self._theta_d
        return (
            state.kinetic_energy_j
            + state.gravity_energy_j
            + state.spring_energy_j
            + 0.5 * float(self._k_p @ (e * e))
            - float(self._tau_hold @ state.theta)
        )

    def _see(self, state: RobotState) -> None:
        """The robot state the next decisions use (CoM, CoP, support polygon)."""
        self._state_now = state
        self._com_now = state.com
        self._cop_now = state.cop if np.isfinite(state.cop).all() else state.com
        self._polygon_now = (
            state.support_polygon if len(state.support_polygon) else (np.zeros((1, 2)))
        )

    def step(self, state: RobotState) -> JointReference:
        c = self.config
        self._see(state)
        t = state.time_s
        if t >= self._next_tick:
            self._next_tick = t + c.tick_s - 1e-9
            self._tick(state)
        return self._reference()

    def _reference(self) -> JointReference:
        """The reference of the present q_d, K_P and hold torques (K_D follows K_P): the same
        object while they are the same arrays (the SEA law computes its feed-forward once per
        object)."""
        ref = self._ref_now
        if (
            ref is None
            or ref.q_d is not self._q_d
            or ref.k_p is not self._k_p
            or ref.tau_hold is not self._tau_hold
        ):
            ref = JointReference(self._q_d, self._k_p, self._damping(), self._tau_hold)
            self._ref_now = ref
        return ref

    def _tick(self, state: RobotState) -> None:
        c = self.config
        sup = self.supervisor
        t = state.time_s
        e_sgn = 0
        if t >= self._next_energy:
            self._next_energy = t + c.energy_period_s - 1e-9
            v = self._energy(state)
            if self._v_prev is not None:
                e_sgn = energy_sign(v, self._v_prev, sup.config.energy_deadband_j)
            self._v_prev = v
            if e_sgn != 0:
                self._last_e_sgn = e_sgn
            self.telemetry_now.v_t_j = v
            self.telemetry_now.e_sgn = e_sgn
        lean_err = (
            lean_error(state, self.lean_target_xy) if self.lean_target_xy is not None else math.inf
        )
        posture_before = sup.posture
        # restored: back at the standing stiffness (k_P,max at rest is the ceiling)
        k_restored = self.k_scalar >= 0.98 * self.k_scalar_ceiling
        if self._forced_lean is None:
            v_xy = state.com_velocity[:2]
            # |v_xy| as np.linalg.norm computes it (sqrt of the dot), without its dispatch
            sup.on_tick(t, e_sgn, lean_err, math.sqrt(v_xy.dot(v_xy)), k_restored)
        if sup.posture is not posture_before:
            if sup.posture is Posture.LEAN:
                self._set_reference(self._lean_posture, state, lean_start_s=t)
            else:
                self._set_reference(self.ds.home, state)
        elif self._lean_start_s is not None:
            self._follow_lean(state)
        k_before = self._k_p
        self._schedule_stiffness(state, e_sgn)
        # (the same array: same gains, `_schedule_stiffness` keeps it for the same scalar)
        if (
            self._v_prev is not None
            and k_before is not self._k_p
            and not (k_before == self._k_p).all()  # np.array_equal for equal shapes
        ):
            e = state.theta - self._theta_d  # V_T's K_P term moved with the gains
            self._v_prev += 0.5 * float((self._k_p - k_before) @ (e * e))
        mode = str(sup.mode)
        self.telemetry_now.mode = mode
        self.telemetry_now.k_p_sagittal_mean = self._gain_terms().drive_k_p_mean
        if not self.gain_log or self.gain_log[-1][1] != mode:
            self.gain_log.append((t, mode, self.telemetry_now.k_p_sagittal_mean))

    def _k_rise_target(self, state: RobotState) -> float:
        """k_P,max from actuator saturation (eq. 20-22), clamped to [k_min, ceiling].

        With motor-side gravity compensation eq. 5 is tau_m = K_P (theta_d - theta) +
        tau_hold - K_D dtheta exactly (theta_d = q_d + K^-1 tau_hold), so eq. 21 is taken
        with q_E = theta_d - theta and u_gc = tau_hold: then u_gc does not depend on K_P and
        the quadratic of eq. 22 is exact.
        """
        idx = DRIVE_INDEX
        k_max = k_p_max_from_saturation(
            self._theta_d[idx] - state.theta[idx],
            state.dtheta[idx],
            self._hold_drive()[0],
            self._tau_max_drive,
            self._rotor_inertia_drive,
            self.config.xi_d,
            k_p_floor=self.k_scalar_min,
            k_p_ceiling=self.k_scalar_ceiling,
        )
        return k_max.k_p_max

    def _schedule_stiffness(self, state: RobotState, e_sgn: int) -> None:
        sup = self.supervisor
        if sup.stiffness is Stiffness.LOW:
            self.k_scalar = self.k_scalar_min  # lowering never injects energy (eq. 10)
            if math.isnan(self.k_min_reached_s):
                self.k_min_reached_s = state.time_s
        elif sup.stiffness is Stiffness.NOMINAL:
            self.k_scalar = (
                self.k_scalar_nominal
                if sup.mode is not Mode.SETTLED
                else max(self.k_scalar, self.k_scalar_min)
            )
        else:  # RISING toward k_P,max, gated by eq. 19 and rate limited by eq. 10
            c = self.config
            idx = DRIVE_INDEX
            theta_d, theta, dtheta = self._theta_d[idx], state.theta[idx], state.dtheta[idx]
            e = theta - theta_d  # -q_E: the same norm
            gains = self._gain_terms()
            allowed = stiffness_may_rise(self._last_e_sgn, e, c.rise_tolerance_rad)
            # the norms of eq. 20-22 as np.linalg.norm computes them (sqrt of the dot); a
            # non-finite state raises in `stiffness_may_rise` or `rate_limited_stiffness`
            target = k_p_max_from_norms(
                math.sqrt(float(e.dot(e))),
                math.sqrt(float(dtheta.dot(dtheta))),
                self._hold_drive()[1],
                self._tau_max_norm,
                self._rotor_inertia_norm,
                c.xi_d,
                self.k_scalar_min,
                self.k_scalar_ceiling,
            ).k_p_max
            step = rate_limited_stiffness(
                gains.drive_k_p,
                target * self.w_k,
                e,
                dtheta,
                gains.drive_damping,
                c.tick_s,
                rise_allowed=allowed,
                allowance_j=self.rise_allowance_j,
            )
            self.k_scalar = float((step.k_p / self.w_k).max())
        if self.k_scalar != self._k_p_scalar:  # the same scalar keeps the same gains array
            self._k_p = self._gains(self.k_scalar)
            self._k_p_scalar = self.k_scalar

    def _hold_drive(self) -> tuple[NDArray[np.float64], float]:
        """(tau_hold on the six drives, its norm as np.linalg.norm computes it), taken once
        per hold-torque array."""
        cached = self._hold_drive_now
        if cached is None or cached[0] is not self._tau_hold:
            drive = self._tau_hold[DRIVE_INDEX]
            norm = math.sqrt(float(drive.dot(drive)))
            cached = self._hold_drive_now = (self._tau_hold, drive, norm)
        return cached[1], cached[2]

    def _gain_terms(self) -> _GainTerms:
        """What the tick derives from the present gains array, computed once per array."""
        terms = self._gain_terms_now
        if terms is None or terms.k_p is not self._k_p:
            k_p = self._k_p
            k_d = rotor_damping(k_p, self.k_spring, DAMPING_RATIO)
            k_p_drive = k_p[DRIVE_INDEX]
            terms = _GainTerms(
                k_p,
                k_d,
                coman.ROTOR_DAMPING + k_d[DRIVE_INDEX],
                k_p_drive,
                float(k_p_drive.sum()) / k_p_drive.size,  # np.mean's reduction, no dispatch
            )
            self._gain_terms_now = terms
        return terms

    def _damping(self) -> NDArray[np.float64]:
        """K_D per drive: eq. 20 and 28-29 give 2 xi sqrt(J k_P) distributed by W_D; the rotor
        actually rides on K_P + K (eq. 2), so the damping is taken against both, with the
        fixed-gain baselines' ratio: at nominal gains the scheme damps like fixed-high."""
        return self._gain_terms().k_d

    def telemetry(self) -> dict[str, float]:
        t = self.telemetry_now
        return {"k_p_mean": t.k_p_sagittal_mean, "v_t_j": t.v_t_j, "e_sgn": float(t.e_sgn)}
