"""The constant-acceleration Kalman ball tracker, the default estimator (``"kf"``).

``KalmanBallTracker`` is a 9-state constant-acceleration filter (filterpy) of (p, v, a)
driven by white jerk (``estimate.white_jerk_process_noise``), with the measurement
covariance of ``geometry.ball_measurement`` (depth noise model along the ray, pixel noise
across it), Mahalanobis gating, prediction through missed frames, and track start / loss
rules (``TrackerConfig``). dt comes from the stamps, so irregular and dropped frames are
handled. Its start rules also start the pendulum tracker (``pendulum``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from filterpy.kalman import KalmanFilter
from numpy.typing import NDArray

from perception.estimate import BallEstimate, _check_stamp, _transition_and_noise
from perception.geometry import Measurement, _largest_eigenvalue_exceeds

__all__ = ["KalmanBallTracker", "TrackerConfig"]

_I3 = np.eye(3)
_I9 = np.eye(9)


def _kf_predict(kf: KalmanFilter, f: NDArray[np.float64], q: NDArray[np.float64]) -> None:
    """``kf.predict()`` with F = f, Q = q: filterpy's arithmetic (no control input, fading
    memory alpha 1, and 1.0 * M is M), without its x_prior / P_prior copies."""
    kf.F, kf.Q = f, q
    kf.x = np.dot(f, kf.x)
    kf.P = np.dot(np.dot(f, kf.P), f.T) + q


def _kf_update(kf: KalmanFilter, z: NDArray[np.float64], r: NDArray[np.float64]) -> None:
    """``kf.update(z, R=r)`` for H = [I 0] (position measured), the same values as
    filterpy's: its products with H only pick entries (H x = x[:3], P H^T = P[:, :3],
    K H = [K 0], exact: every other term is a product with 0), and the remaining
    products are the same numpy calls on the same layouts. Skips filterpy's
    reshaping, deep copy of z and x_post / P_post copies."""
    x, p = kf.x, kf.P
    y = z - x[:3]
    pht = np.ascontiguousarray(p[:, :3])
    s = pht[:3] + r
    si = np.linalg.inv(s)
    k = np.dot(pht, si)
    kf.y, kf.S, kf.SI, kf.K = y, s, si, k
    kf.x = x + np.dot(k, y)
    kh = np.zeros((9, 9))
    kh[:, :3] = k
    i_kh = _I9 - kh
    kf.P = np.dot(np.dot(i_kh, p), i_kh.T) + np.dot(np.dot(k, r), k.T)


@dataclass(frozen=True)
class TrackerConfig:
    """Kalman tracker tuning.

    jerk_psd: white-jerk spectral density [m^2/s^5]. 150 from the physics of the 1 m
    pendulum impactor: its jerk is about g omega (tangential g cos(phi) phi', normal
    2 g sin(phi) phi'), up to 9.81 x 2.03 = 20 m/s^3 at the highest paper level, and it is
    smooth, so over the filter's memory T (~0.4 s, 10 frames) the acceleration drifts
    coherently by j T, matched by white jerk of PSD j^2 T = 160 (the former 400 was a fit;
    on dev seeds 50-400 all keep the pendulum time-to-impact within 10 ms for dh >= 0.13);
    init_velocity_sigma_mps and init_acceleration_sigma_mps2: prior sigmas at track start;
    gate_chi2: Mahalanobis gate on the 3-D innovation (16.27 = 99.9 % for 3 dof);
    confirm_hits: consistent detections to
    start a track; max_misses: missed frames in a row before the track is lost;
    max_position_sigma_m: the track is lost when the largest position sigma grows beyond it;
    max_gap_s: a gap between stamps longer than this restarts the track;
    reinit_after_rejections: gated-out measurements in a row after which the track restarts
    from the newest one (the filter, not the ball, is wrong then).
    release_confirm_hits: with a release point set (``set_release_point``: where the ball
    was held while the background was learned), a track whose first detection lies within
    release_gate_m of it and whose later detections move away from it (each farther than
    the one before, by more than release_min_step_m) is confirmed after this many hits
    instead of confirm_hits: a ball leaving its hold is what the robot waits for, and a
    second object elsewhere still needs confirm_hits.
    """

    jerk_psd: float = 150.0
    init_velocity_sigma_mps: float = 3.0
    init_acceleration_sigma_mps2: float = 15.0
    gate_chi2: float = 16.27
    confirm_hits: int = 3
    max_misses: int = 8
    max_position_sigma_m: float = 0.3
    max_gap_s: float = 1.0
    reinit_after_rejections: int = 3
    release_confirm_hits: int = 2
    release_gate_m: float = 0.05
    release_min_step_m: float = 0.001

    def __post_init__(self) -> None:
        checks: list[tuple[str, bool, str]] = [
            ("release_confirm_hits", self.release_confirm_hits >= 1, ">= 1"),
            ("release_gate_m", self.release_gate_m > 0.0, "> 0"),
            ("release_min_step_m", self.release_min_step_m >= 0.0, ">= 0"),
            ("reinit_after_rejections", self.reinit_after_rejections >= 1, ">= 1"),
            ("jerk_psd", self.jerk_psd > 0.0, "> 0"),
            ("init_velocity_sigma_mps", self.init_velocity_sigma_mps > 0.0, "> 0"),
            ("init_acceleration_sigma_mps2", self.init_acceleration_sigma_mps2 > 0.0, "> 0"),
            ("gate_chi2", self.gate_chi2 > 0.0, "> 0"),
            ("confirm_hits", self.confirm_hits >= 1, ">= 1"),
            ("max_misses", self.max_misses >= 0, ">= 0"),
            ("max_position_sigma_m", self.max_position_sigma_m > 0.0, "> 0"),
            ("max_gap_s", self.max_gap_s > 0.0, "> 0"),
        ]
        for name, ok, allowed in checks:
            if not ok:
                raise ValueError(f"{name}={getattr(self, name)!r}: allowed range is {allowed}")


class KalmanBallTracker:
    """Constant-acceleration Kalman filter (9 states p, v, a) with track management.

    Start: ``confirm_hits`` detections in a row, each inside the gate of the filter started
    at the first one. Loss: more than ``max_misses`` missed (or gated-out) frames in a row,
    or a position sigma above ``max_position_sigma_m``. Estimates are returned once the
    track is confirmed, also for missed frames (pure prediction).
    """

    def __init__(self, config: TrackerConfig = TrackerConfig()) -> None:
        self.config = config
        self._clock: float | None = None  # last stamp seen, kept across resets
        self._release_point: NDArray[np.float64] | None = None
        self._release_covariance: NDArray[np.float64] | None = None
        self.reset()

    def set_release_point(self, position_world: NDArray[np.float64] | None,
                          covariance_world: NDArray[np.float64] | None = None) -> None:
        """Where the ball is held before its release (None: unknown) and the covariance of
        that measurement (None: unknown); see TrackerConfig."""
        self._release_point = (None if position_world is None
                               else np.asarray(position_world, dtype=np.float64).copy())
        self._release_covariance = (None if position_world is None or covariance_world is None
                                    else np.asarray(covariance_world, dtype=np.float64).copy())

    def _leaving_release(self, position: NDArray[np.float64]) -> bool:
        """Whether this tentative track, with this new position, is leaving the hold."""
        c = self.config
        if self._release_point is None or not self._tentative:
            return False
        d = float(np.linalg.norm(position - self._release_point))
        last = self._tentative[-1]
        if len(self._tentative) == 1 and last > c.release_gate_m:
            return False
        return d > last + c.release_min_step_m

    def reset(self) -> None:
        self._kf: KalmanFilter | None = None
        self._stamp: float | None = None
        self._hits = 0
        self._misses = 0
        self._used = 0
        self._confirmed = False
        self.last_nis: float | None = None
        self.rejected = 0
        self._rejected_in_row = 0
        self._tentative: list[float] = []  # distances from the release point while tentative
        self._leaving = True

    @property
    def is_tracking(self) -> bool:
        return self._confirmed

    @property
    def hits(self) -> int:
        """Measurements fused by the current (tentative or confirmed) track."""
        return self._hits

    @property
    def leaving_release(self) -> bool:
        """Whether the current track began at the release point and has moved away from it
        at every hit (``TrackerConfig.release_confirm_hits``)."""
        return self._release_point is not None and bool(self._tentative) and self._leaving

    @property
    def started_near_release(self) -> bool:
        """Whether the current track's first detection lay within release_gate_m of the
        release point (whether or not it then moved away at every hit)."""
        return (self._release_point is not None and bool(self._tentative)
                and self._tentative[0] <= self.config.release_gate_m)

    @property
    def release_point(self) -> NDArray[np.float64] | None:
        """The release point set by ``set_release_point`` (None: unknown)."""
        return None if self._release_point is None else self._release_point.copy()

    @property
    def release_covariance(self) -> NDArray[np.float64] | None:
        """The release point's (3, 3) covariance set by ``set_release_point`` (or None)."""
        return None if self._release_covariance is None else self._release_covariance.copy()

    def _start(self, m: Measurement) -> None:
        c = self.config
        kf = KalmanFilter(dim_x=9, dim_z=3)
        kf.x = np.concatenate([m.position_world, np.zeros(6)])
        kf.P = np.diag(
            np.concatenate([
                np.diag(m.covariance_world),
                np.full(3, c.init_velocity_sigma_mps**2),
                np.full(3, c.init_acceleration_sigma_mps2**2),
            ])
        )
        kf.P[:3, :3] = m.covariance_world
        kf.H = np.hstack([_I3, np.zeros((3, 6))])
        self._kf = kf
        self._hits = 1
        self._misses = 0
        self._used = 1
        self._confirmed = self._hits >= c.confirm_hits
        self._tentative = []
        self._leaving = self._release_point is not None
        if self._release_point is not None:
            self._tentative.append(float(np.linalg.norm(m.position_world - self._release_point)))

    def _estimate(self) -> BallEstimate:
        assert self._kf is not None and self._stamp is not None
        x = self._kf.x.reshape(9)
        return BallEstimate(
            x[:3].copy(), x[3:6].copy(), x[6:].copy(), self._kf.P.copy(), self._stamp, self._used
        )

    def predict(self, stamp_s: float) -> BallEstimate | None:
        if self._kf is None or self._stamp is None:
            return None
        # _extrapolate(self._estimate(), ...) without the estimate's copies: the same
        # products on the same (C-contiguous) state and covariance
        kf = self._kf
        f = _transition_and_noise(stamp_s - self._stamp, 0.0)[0]
        q = _transition_and_noise(max(stamp_s - self._stamp, 0.0), self.config.jerk_psd)[1]
        x = f @ kf.x
        p = f @ np.ascontiguousarray(kf.P) @ f.T + q
        return BallEstimate(x[:3], x[3:6], x[6:], p, stamp_s, self._used)

    def update(self, stamp_s: float, measurement: Measurement | None) -> BallEstimate | None:
        c = self.config
        _check_stamp(self._clock, stamp_s)
        self._clock = stamp_s
        if self._kf is not None and self._stamp is not None:
            if stamp_s - self._stamp > c.max_gap_s:
                self.reset()
        if self._kf is None:
            if measurement is not None:
                self._start(measurement)
                self._stamp = stamp_s
            return self._estimate() if self._confirmed else None
        kf = self._kf
        assert self._stamp is not None
        dt = stamp_s - self._stamp
        if dt > 0.0:
            _kf_predict(kf, *_transition_and_noise(dt, c.jerk_psd))
        self._stamp = stamp_s
        accepted = False
        if measurement is not None:
            z = measurement.position_world
            r = measurement.covariance_world
            innovation = z - kf.x.reshape(9)[:3]
            s = kf.P[:3, :3] + r
            nis = float(innovation @ np.linalg.solve(s, innovation))
            self.last_nis = nis
            if nis <= c.gate_chi2:
                if not self._confirmed and self._leaving:
                    self._leaving = self._leaving_release(z)
                    self._tentative.append(float(np.linalg.norm(z - self._release_point)))
                _kf_update(kf, z, r)
                accepted = True
                self._used += 1
                self._hits += 1
                self._misses = 0
                self._rejected_in_row = 0
                if self._hits >= c.confirm_hits or (
                    self._leaving and self._hits >= c.release_confirm_hits
                ):
                    self._confirmed = True
            else:
                self.rejected += 1
                self._rejected_in_row += 1
                if self._confirmed and self._rejected_in_row >= c.reinit_after_rejections:
                    rejected = self.rejected
                    self.reset()
                    self.rejected = rejected
                    self._start(measurement)
                    self._stamp = stamp_s
                    return None
        if not accepted:
            if not self._confirmed:
                # tentative track broken: start again from this measurement (or nothing)
                self.reset()
                if measurement is not None:
                    self._start(measurement)
                    self._stamp = stamp_s
                return None
            self._misses += 1
        if self._misses > c.max_misses or _largest_eigenvalue_exceeds(
                kf.P[:3, :3], c.max_position_sigma_m**2, c.max_position_sigma_m):
            self.reset()
            return None
        return self._estimate() if self._confirmed else None

