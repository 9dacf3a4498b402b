"""Pendulum-constrained ball tracker: an extended Kalman filter on a ball that hangs from a
fixed pivot (a prior about pendulum impactors, paper 003 section IV's experiments).

Paper 003 section III-A estimates v and a by finite differences and predicts the impact
with eq. 15; the ball of its experiments (and of ours) is a pendulum. A constant-
acceleration model of a pendulum is wrong by construction: its tangential acceleration
g sin(theta) decays to zero toward the bottom while the centripetal one grows
(docs/perception.md). This module tracks the pendulum itself.

State x = (p, v, c): ball centre p, velocity v, pivot c (world frame, z up) [m, m/s, m].
The ball moves on the sphere |p - c| = L about the pivot under gravity and the rod's
tension (a spherical pendulum; the planar, hinged one is the special case). With
r = p - c, L^2 = r . r, twice differentiating the constraint (r . a + v . v = 0) gives the
tension and the dynamics (``pendulum_model``)

    p' = v,    v' = -g e_z - ((v . v - g r_z) / L^2) r,    c' = 0,

integrated by RK4 between frames (EKF prediction; the Jacobian by finite differences of
the same integration). Measurements are the 3D ball centres of ``geometry`` (linear,
H = [I 0 0]). Two pseudo-measurements enforce the rigid rod after each update: the rod
length |r| = L_rod (sigma ``rod_length_sigma_m``) and zero radial velocity r . v / |r| = 0.
Process noise: white acceleration on v (unmodelled forces) and none on the pivot
(``PendulumTrackerConfig`` justifies the values).

Track start reuses the constant-acceleration tracker's rules (``KalmanBallTracker``:
confirmation after 3 hits, or 2 for a ball leaving its release point). At confirmation
the EKF is initialised from that filter's (p, v) and their covariance, with the pivot one
rod length from the ball, perpendicular to v, in the vertical plane containing v (a ball
released from rest swings in the vertical plane of its first motion); the pivot's
covariance is the linearised image of the (p, v) covariance plus the rod-length sigma.
Estimates are ``PendulumBallEstimate`` (a ``BallEstimate`` with the pivot and the (p, v, c)
covariance); their acceleration is the model's, their (p, v, a) covariance its linearised
image. ``time_to_plane_tracked`` integrates the same dynamics to a plane (t_B of eq. 15).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.estimate import BallEstimate, _check_stamp
from perception.geometry import Measurement
from perception.kalman_tracker import KalmanBallTracker, TrackerConfig
from perception.pendulum_model import GRAVITY_MPS2, pendulum_acceleration, propagate_pendulum

__all__ = [
    "GRAVITY_MPS2",
    "PendulumBallEstimate",
    "PendulumBallTracker",
    "PendulumTrackerConfig",
    "pendulum_acceleration",
    "propagate_pendulum",
]

_I3 = np.eye(3)
_EZ = np.array([0.0, 0.0, 1.0])


def _jacobian(fun, x: NDArray[np.float64], eps: float = 1e-6) -> tuple[NDArray, NDArray]:
    """fun(x0) and its Jacobian by forward differences, all in one vectorised call."""
    pts = np.vstack([x[None], x[None] + eps * np.eye(len(x))])
    out = fun(pts)
    return out[0], (out[1:] - out[0]).T / eps


def _release_guess(release: NDArray, z: NDArray, t_first: float, rod_length_m: float,
                   gravity: float) -> NDArray | None:
    """Initial (p_r, c, t_r) of the release fit (``PendulumBallTracker._release_fit``)
    from the release point and the measurements z (n, 3), the first at t_first: the pivot
    above p_r, perpendicular to the chord to the newest measurement, in its vertical plane;
    t_r from the first measurement's arc at the swing's initial tangential acceleration.
    None when the chord or that acceleration is (nearly) zero."""
    d = z[-1] - release
    if np.linalg.norm(d) < 1e-6:
        return None
    d /= np.linalg.norm(d)
    up = _EZ - d[2] * d
    if np.linalg.norm(up) < 1e-6:
        return None
    pivot = release + rod_length_m * up / np.linalg.norm(up)
    sin0 = math.sqrt(max(1.0 - ((pivot[2] - release[2]) / rod_length_m) ** 2, 0.0))
    if sin0 < 1e-3:
        return None
    arc = float(np.linalg.norm(z[0] - release))
    t_r = t_first - math.sqrt(2.0 * arc / (gravity * sin0))
    return np.concatenate([release, pivot, [t_r]])


def _residuals_and_jacobian(residuals, theta: NDArray,
                            eps: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """The points theta and theta + eps_j e_j (8, 7), the residuals at theta and their
    Jacobian by forward differences, from one vectorised call of residuals."""
    pts = np.vstack([theta[None], theta[None] + np.diag(eps)])
    res = residuals(pts)
    return pts, res[0], (res[1:] - res[0]).T / eps[None]


def _gauss_newton(residuals, theta: NDArray, eps: NDArray, t_first: float,
                  iterations: int = 20) -> NDArray | None:
    """theta (p_r, c, t_r) after Gauss-Newton steps on residuals until a step is below
    1e-7 m and 1e-6 s; None when t_r reaches t_first (the release must come before the
    first measurement) or it has not converged after iterations steps."""
    for _ in range(iterations):
        _, r0, jac = _residuals_and_jacobian(residuals, theta, eps)
        step = np.linalg.lstsq(jac, -r0, rcond=None)[0]
        theta = theta + step
        if theta[6] >= t_first:
            return None
        if np.max(np.abs(step[:6])) < 1e-7 and abs(step[6]) < 1e-6:
            return theta
    return None


@dataclass(frozen=True)
class PendulumTrackerConfig:
    """Pendulum EKF tuning (``perception.pendulum``).

    rod_length_m: pivot to ball centre [m] (1.0: the impactor of DESIGN.md and paper 003's
    experiments); rod_length_sigma_m: how well it is known (a rod measured with a tape,
    5 mm); it sets the pivot prior at initialisation and the sigma of the rod-length
    pseudo-measurement (0 or None-like large values: use rod_length_constraint=False).
    rod_length_constraint: apply |p - c| = rod_length_m after every update (off: the rod
    length is only a prior at initialisation and is then estimated through the pivot).
    radial_velocity_sigma_mps: sigma of the rigid-rod pseudo-measurement r . v / |r| = 0
    (a rigid rod: zero; 1 mm/s for conditioning).
    acceleration_psd: white-acceleration spectral density on v [m^2/s^3], the forces the
    point-mass model leaves out. From the physics of the impactor (6 kg ball, radius 0.1 m,
    on a 0.05 kg, 0.9 m rod): a physical pendulum's tangential acceleration is
    m g d / I = 0.9975 of the point mass's (ball inertia 2/5 m R^2, rod), <= 0.015 m/s^2 at
    the largest release; air drag 0.5 rho Cd A v^2 / m <= 0.006 m/s^2 at 2 m/s. Taking
    a_m = 0.05 m/s^2 (about 2.5x their sum, for hinge friction and a real rig) coherent
    over one swing to the bottom (T ~ 0.5 s): PSD a_m^2 T = 1.25e-3.
    pivot_psd: random walk of the pivot [m^2/s] (a fixed pivot: 0, tiny for conditioning).
    gravity_mps2: g. start: the constant-acceleration tracker's config for track start
    (confirmation, release point) and the gate / loss rules, which this filter shares.
    """

    rod_length_m: float = 1.0
    rod_length_sigma_m: float = 0.005
    rod_length_constraint: bool = True
    radial_velocity_sigma_mps: float = 0.001
    acceleration_psd: float = 1.25e-3
    pivot_psd: float = 1e-10
    gravity_mps2: float = GRAVITY_MPS2
    start: TrackerConfig = TrackerConfig()

    def __post_init__(self) -> None:
        checks: list[tuple[str, bool, str]] = [
            (
                "rod_length_m",
                math.isfinite(self.rod_length_m) and self.rod_length_m > 0.0,
                "finite and > 0",
            ),
            ("rod_length_sigma_m", self.rod_length_sigma_m > 0.0, "> 0"),
            ("radial_velocity_sigma_mps", self.radial_velocity_sigma_mps > 0.0, "> 0"),
            ("acceleration_psd", self.acceleration_psd > 0.0, "> 0"),
            ("pivot_psd", self.pivot_psd >= 0.0, ">= 0"),
            (
                "gravity_mps2",
                math.isfinite(self.gravity_mps2) and self.gravity_mps2 > 0.0,
                "finite and > 0",
            ),
        ]
        for name, ok, allowed in checks:
            if not ok:
                raise ValueError(f"{name}={getattr(self, name)!r}: allowed range is {allowed}")


@dataclass(frozen=True, eq=False)
class PendulumBallEstimate(BallEstimate):
    """A ``BallEstimate`` of the pendulum tracker: also the pivot (3,) [m], the (9, 9)
    covariance of (p, v, pivot) and the gravity of the model, for predictions along the
    swing (``time_to_plane_tracked``)."""

    pivot: NDArray[np.float64] = None  # type: ignore[assignment]
    state_covariance: NDArray[np.float64] = None  # type: ignore[assignment]
    gravity_mps2: float = GRAVITY_MPS2

    @property
    def pendulum_state(self) -> NDArray[np.float64]:
        """(9,) stacked p, v, pivot."""
        return np.concatenate([self.position, self.velocity, self.pivot])


def _to_estimate(
    x: NDArray, p: NDArray, stamp_s: float, used: int, g: float
) -> PendulumBallEstimate:
    acc, jac_a = _jacobian(lambda s: pendulum_acceleration(s, g), x)
    jac = np.zeros((9, 9))
    jac[:6, :6] = np.eye(6)
    jac[6:, :] = jac_a
    return PendulumBallEstimate(
        x[:3].copy(),
        x[3:6].copy(),
        acc,
        jac @ p @ jac.T,
        stamp_s,
        used,
        pivot=x[6:].copy(),
        state_covariance=p.copy(),
        gravity_mps2=g,
    )


class PendulumBallTracker:
    """EKF on the pendulum state (p, v, pivot) with the tracker's start / loss rules."""

    def __init__(self, config: PendulumTrackerConfig = PendulumTrackerConfig()) -> None:
        self.config = config
        self._starter = KalmanBallTracker(config.start)
        self._clock: float | None = None
        self.reset()

    def set_release_point(
        self,
        position_world: NDArray[np.float64] | None,
        covariance_world: NDArray[np.float64] | None = None,
    ) -> None:
        """Where the ball is held before its release and that measurement's covariance
        (track start, ``TrackerConfig``; the release fit of ``_release_fit``)."""
        self._starter.set_release_point(position_world, covariance_world)

    def reset(self) -> None:
        self._starter.reset()
        self._x: NDArray[np.float64] | None = None
        self._p: NDArray[np.float64] | None = None
        self._stamp: float | None = None
        self._used = 0
        self._misses = 0
        self._rejected_in_row = 0
        self.rejected = 0
        self.last_nis: float | None = None
        self._pending: list[Measurement] = []  # measurements of the tentative track
        self.started_from_release = False

    @property
    def is_tracking(self) -> bool:
        return self._x is not None

    @property
    def pivot(self) -> NDArray[np.float64] | None:
        """The estimated pivot (3,) [m], None when not tracking."""
        return None if self._x is None else self._x[6:].copy()

    # ------------------------------------------------------------------ model
    def _process_noise(self, dt: float) -> NDArray[np.float64]:
        c = self.config
        q = np.zeros((9, 9))
        q[:6, :6] = (
            np.kron(np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]]), _I3)
            * c.acceleration_psd
        )
        q[6:, 6:] = _I3 * (c.pivot_psd * dt)
        return q

    def _propagate(self, x: NDArray, p: NDArray, dt: float) -> tuple[NDArray, NDArray]:
        if dt <= 0.0:
            return x, p
        g = self.config.gravity_mps2
        x1, f = _jacobian(lambda s: propagate_pendulum(s, dt, g), x)
        return x1, f @ p @ f.T + self._process_noise(dt)

    def _constrain(self, iterations: int = 3) -> None:
        """Rigid-rod pseudo-measurements: |r| = L (optional) and r . v / |r| = 0, as an
        iterated EKF update (re-linearised at the updated state, Gauss-Newton on the same
        pseudo-measurement: after a large measurement update the pivot can move by
        decimetres, and one linearisation of |r| leaves centimetres of rod error)."""
        assert self._x is not None and self._p is not None
        c = self.config
        x_prior, p_prior = self._x, self._p
        x = x_prior
        var = ([c.rod_length_sigma_m**2] if c.rod_length_constraint else []) + [
            c.radial_velocity_sigma_mps**2
        ]
        r_cov = np.diag(var)
        for _ in range(iterations):
            r = x[:3] - x[6:]
            v = x[3:6]
            n = float(np.linalg.norm(r))
            u = r / n
            vr = float(u @ v)
            rows, res = [], []
            if c.rod_length_constraint:
                rows.append(np.concatenate([u, np.zeros(3), -u]))
                res.append(c.rod_length_m - n)
            dvr_dp = (v - vr * u) / n
            rows.append(np.concatenate([dvr_dp, u, -dvr_dp]))
            res.append(-vr)
            h = np.vstack(rows)
            s = h @ p_prior @ h.T + r_cov
            k = np.linalg.solve(s, h @ p_prior).T
            x = x_prior + k @ (np.array(res) - h @ (x_prior - x))
        ikh = np.eye(9) - k @ h
        self._x = x
        self._p = ikh @ p_prior @ ikh.T + k @ r_cov @ k.T

    def _linear_update(self, innovation: NDArray, h: NDArray, r: NDArray) -> None:
        assert self._x is not None and self._p is not None
        p = self._p
        s = h @ p @ h.T + r
        k = np.linalg.solve(s, h @ p).T
        self._x = self._x + k @ innovation
        ikh = np.eye(9) - k @ h
        self._p = ikh @ p @ ikh.T + k @ r @ k.T  # Joseph form

    def _release_fit(self, stamp_s: float) -> tuple[NDArray, NDArray] | None:
        """(x, P) at stamp_s from the swing released from rest at the release point.

        A ball that leaves its hold starts at rest at the release point p_r (measured on the
        learned background) at an unknown instant t_r: its path is then fixed by the pivot
        c (one rod length from p_r) and t_r alone. Gauss-Newton over (p_r, c, t_r) with the
        priors p_r ~ N(release point, its measurement's covariance; R_1 of the first
        measurement when unknown), |p_r - c| ~ N(L, sigma_L^2), and the tentative measurements
        z_i ~ N(p(t_i), R_i); the state at stamp_s and its covariance are the fit's,
        propagated. None when the fit does not converge, its chi^2 fails the gate
        (TrackerConfig.gate_chi2 scaled to its degrees of freedom), or t_r is not before
        the first measurement.
        """
        c = self.config
        g = c.gravity_mps2
        ms = self._pending
        release = self._starter.release_point
        if release is None or len(ms) < 2:
            return None
        big_l = c.rod_length_m
        t = np.array([m.stamp_s for m in ms])
        # whitening of each residual block
        cov_r = self._starter.release_covariance
        w_r = np.linalg.cholesky(
            np.linalg.inv(ms[0].covariance_world if cov_r is None else cov_r)
        ).T
        w_m = [np.linalg.cholesky(np.linalg.inv(m.covariance_world)).T for m in ms]
        z = np.stack([m.position_world for m in ms])

        def states_at(theta: NDArray, stamp: float) -> NDArray:
            """(K, 9) states at stamp of K parameter vectors theta (K, 7)."""
            x0 = np.hstack([theta[:, :3], np.zeros((len(theta), 3)), theta[:, 3:6]])
            return propagate_pendulum(x0, stamp - theta[:, 6], g)

        def residuals(theta: NDArray) -> NDArray:
            """(K, m) whitened residuals of K parameter vectors."""
            out = [((theta[:, :3] - release) @ w_r.T)]
            rod = np.linalg.norm(theta[:, :3] - theta[:, 3:6], axis=1) - big_l
            out.append((rod / c.rod_length_sigma_m)[:, None])
            for i in range(len(ms)):
                p = states_at(theta, float(t[i]))[:, :3]
                out.append((p - z[i]) @ w_m[i].T)
            return np.hstack(out)

        theta = _release_guess(release, z, t[0], big_l, g)
        if theta is None:
            return None
        eps = np.array([1e-6] * 6 + [1e-6])
        theta = _gauss_newton(residuals, theta, eps, t[0])
        if theta is None:
            return None
        pts, r0, jac = _residuals_and_jacobian(residuals, theta, eps)
        dof = len(r0) - len(theta)
        if float(r0 @ r0) > self.config.start.gate_chi2 * dof / 3.0 + 1e-9 and dof > 0:
            return None
        cov_theta = np.linalg.inv(jac.T @ jac)
        xs = states_at(pts, stamp_s)
        x, jx = xs[0], (xs[1:] - xs[0]).T / eps[None]
        return x, jx @ cov_theta @ jx.T

    def _initialise(self, start: BallEstimate) -> None:
        """The EKF from the confirmed constant-acceleration track (module docstring)."""
        c = self.config

        def pivot_of(pv: NDArray) -> NDArray:
            p, v = pv[:, :3], pv[:, 3:6]
            vn = v / np.linalg.norm(v, axis=1, keepdims=True)
            up = _EZ[None] - vn[:, 2:3] * vn  # e_z without its part along v
            up /= np.linalg.norm(up, axis=1, keepdims=True)
            return p + c.rod_length_m * up

        fit = self._release_fit(start.stamp_s) if self._starter.started_near_release else None
        self.started_from_release = fit is not None
        if fit is not None:
            x, cov = fit
        else:
            pv = np.concatenate([start.position, start.velocity])
            pivot, jac_c = _jacobian(pivot_of, pv)
            g = np.vstack([np.eye(6), jac_c])  # (9, 6)
            cov = g @ start.covariance[:6, :6] @ g.T
            u = (pv[:3] - pivot) / np.linalg.norm(pv[:3] - pivot)
            cov[6:, 6:] += c.rod_length_sigma_m**2 * np.outer(u, u)
            x = np.concatenate([pv, pivot])
        self._x = x
        self._p = 0.5 * (cov + cov.T)
        self._stamp = start.stamp_s
        self._used = start.measurements_used
        self._misses = 0
        self._rejected_in_row = 0
        if fit is None:
            self._constrain()

    # ------------------------------------------------------------------ estimator API
    def _estimate(self) -> PendulumBallEstimate:
        assert self._x is not None and self._p is not None and self._stamp is not None
        return _to_estimate(self._x, self._p, self._stamp, self._used, self.config.gravity_mps2)

    def predict(self, stamp_s: float) -> PendulumBallEstimate | None:
        if self._x is None or self._p is None or self._stamp is None:
            return None
        x, p = self._propagate(self._x, self._p, max(stamp_s - self._stamp, 0.0))
        return _to_estimate(x, p, stamp_s, self._used, self.config.gravity_mps2)

    def update(
        self, stamp_s: float, measurement: Measurement | None
    ) -> PendulumBallEstimate | None:
        s = self.config.start
        _check_stamp(self._clock, stamp_s)
        self._clock = stamp_s
        if self._x is not None and self._stamp is not None and stamp_s - self._stamp > s.max_gap_s:
            self.reset()
        if self._x is None:  # tentative: the constant-acceleration tracker's start rules
            hits = self._starter.hits
            start = self._starter.update(stamp_s, measurement)
            if measurement is not None:
                if self._starter.hits == hits + 1 and hits > 0:
                    self._pending.append(measurement)
                elif self._starter.hits == 1:
                    self._pending = [measurement]
            if start is None:
                return None
            self._starter.rejected = 0
            self._initialise(start)
            return self._estimate()
        assert self._p is not None and self._stamp is not None
        self._x, self._p = self._propagate(self._x, self._p, stamp_s - self._stamp)
        self._stamp = stamp_s
        accepted = False
        if measurement is not None:
            z = measurement.position_world
            innovation = z - self._x[:3]
            cov_s = self._p[:3, :3] + measurement.covariance_world
            nis = float(innovation @ np.linalg.solve(cov_s, innovation))
            self.last_nis = nis
            if nis <= s.gate_chi2:
                h = np.hstack([_I3, np.zeros((3, 6))])
                self._linear_update(innovation, h, measurement.covariance_world)
                self._constrain()
                accepted = True
                self._used += 1
                self._misses = 0
                self._rejected_in_row = 0
            else:
                self.rejected += 1
                self._rejected_in_row += 1
                if self._rejected_in_row >= s.reinit_after_rejections:
                    rejected = self.rejected
                    self.reset()
                    self.rejected = rejected
                    self._starter.update(stamp_s, measurement)
                    return None
        if not accepted:
            self._misses += 1
        sigma = math.sqrt(float(np.max(np.linalg.eigvalsh(self._p[:3, :3]))))
        if self._misses > s.max_misses or sigma > s.max_position_sigma_m:
            self.reset()
            return None
        return self._estimate()
