"""Ball state estimators: a constant-acceleration Kalman filter and paper 003's differences.

Paper 003 section III-A computes the velocity v and acceleration a "over a sequence of five
consecutive frames"; ``FiniteDifferenceEstimator`` is that estimator (reading: velocity and
acceleration of the least-squares quadratic through the last five measured positions,
evaluated at the newest stamp, which for even stamps is the five-point finite-difference
stencil and is exact for constant acceleration; position = newest measurement).
``KalmanBallTracker`` is the default: a 9-state constant-acceleration filter (filterpy)
driven by white jerk, with the measurement covariance of ``geometry.ball_measurement``
(depth noise model along the ray, pixel noise across it), Mahalanobis gating, prediction
through missed frames, and track start / loss rules. Both return ``BallEstimate`` and take
dt from the stamps, so irregular and dropped frames are handled. Perception latency is not
simulated here: the caller delays estimates.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal, Protocol

import numpy as np
from filterpy.kalman import KalmanFilter
from numpy.typing import NDArray

from perception.geometry import Measurement, _largest_eigenvalue_exceeds

__all__ = [
    "BallEstimate",
    "BallEstimator",
    "ESTIMATORS",
    "FiniteDifferenceConfig",
    "FiniteDifferenceEstimator",
    "KalmanBallTracker",
    "TrackerConfig",
    "constant_acceleration_transition",
    "make_estimator",
    "white_jerk_process_noise",
]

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


@dataclass(frozen=True, eq=False)
class BallEstimate:
    """Estimated ball state in the world frame at stamp_s.

    position [m], velocity [m/s], acceleration [m/s^2]: (3,) each; covariance: (9, 9) of
    (p, v, a); measurements_used: measurements fused so far (unchanged while predicting
    through missed frames); stamp_s [s].
    """

    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    covariance: NDArray[np.float64]
    stamp_s: float
    measurements_used: int

    @property
    def state(self) -> NDArray[np.float64]:
        """(9,) stacked p, v, a."""
        return np.concatenate([self.position, self.velocity, self.acceleration])


class BallEstimator(Protocol):
    """What the pipeline needs from an estimator."""

    @property
    def is_tracking(self) -> bool: ...

    def update(self, stamp_s: float, measurement: Measurement | None) -> BallEstimate | None:
        """Fuse a measurement (or None: missed) at stamp_s; the estimate when tracking."""
        ...

    def predict(self, stamp_s: float) -> BallEstimate | None:
        """The estimate extrapolated to stamp_s without changing the state."""
        ...

    def reset(self) -> None: ...


def constant_acceleration_transition(dt_s: float) -> NDArray[np.float64]:
    """(9, 9) F of p, v, a under constant acceleration over dt_s."""
    f1 = np.array([[1.0, dt_s, 0.5 * dt_s * dt_s], [0.0, 1.0, dt_s], [0.0, 0.0, 1.0]])
    return np.kron(f1, _I3)


def white_jerk_process_noise(dt_s: float, jerk_psd: float) -> NDArray[np.float64]:
    """(9, 9) Q of a continuous white-jerk model with spectral density jerk_psd [m^2/s^5]."""
    t = dt_s
    q1 = np.array(
        [
            [t**5 / 20.0, t**4 / 8.0, t**3 / 6.0],
            [t**4 / 8.0, t**3 / 3.0, t**2 / 2.0],
            [t**3 / 6.0, t**2 / 2.0, t],
        ]
    )
    return np.kron(q1 * jerk_psd, _I3)


@lru_cache(maxsize=64)
def _transition_and_noise(dt_s: float, jerk_psd: float) -> tuple[NDArray, NDArray]:
    """F and Q for dt_s, cached (frames mostly come at one period); read-only arrays."""
    f = constant_acceleration_transition(dt_s)
    q = white_jerk_process_noise(dt_s, jerk_psd)
    f.flags.writeable = False
    q.flags.writeable = False
    return f, q


def _extrapolate(est: BallEstimate, stamp_s: float, q: NDArray | None) -> BallEstimate:
    dt = stamp_s - est.stamp_s
    f = _transition_and_noise(dt, 0.0)[0]
    x = f @ est.state
    p = f @ est.covariance @ f.T + (q if q is not None else 0.0)
    return BallEstimate(x[:3], x[3:6], x[6:], p, stamp_s, est.measurements_used)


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


def _check_stamp(last: float | None, stamp_s: float) -> None:
    if not math.isfinite(stamp_s):
        raise ValueError(f"stamp_s={stamp_s!r}: must be finite")
    if last is not None and stamp_s < last:
        raise ValueError(f"stamp_s={stamp_s} is before the previous stamp {last}: must not "
                         "decrease")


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


@dataclass(frozen=True)
class FiniteDifferenceConfig:
    """Paper 003's estimator: window_frames measurements (5 in the paper); max_misses
    missed frames in a row before it restarts (predicting with constant acceleration
    meanwhile); max_gap_s: a gap that restarts it."""

    window_frames: int = 5
    max_misses: int = 8
    max_gap_s: float = 1.0

    def __post_init__(self) -> None:
        if self.window_frames < 3:
            raise ValueError(f"window_frames={self.window_frames}: allowed range is >= 3")
        if self.max_misses < 0:
            raise ValueError(f"max_misses={self.max_misses}: allowed range is >= 0")
        if self.max_gap_s <= 0.0:
            raise ValueError(f"max_gap_s={self.max_gap_s}: allowed range is > 0")


class FiniteDifferenceEstimator:
    """Velocity and acceleration from the last five positions (paper 003 section III-A).

    The estimator is linear in the positions, so its covariance is propagated exactly
    from the measurement covariances (assumed independent between frames).
    """

    def __init__(self, config: FiniteDifferenceConfig = FiniteDifferenceConfig()) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        self._window: deque[Measurement] = deque(maxlen=self.config.window_frames)
        self._last: BallEstimate | None = None
        self._stamp: float | None = None
        self._misses = 0
        self._used = 0

    @property
    def is_tracking(self) -> bool:
        return self._last is not None

    def predict(self, stamp_s: float) -> BallEstimate | None:
        return None if self._last is None else _extrapolate(self._last, stamp_s, None)

    def _fit(self) -> BallEstimate:
        ms = list(self._window)
        t_new = ms[-1].stamp_s
        tau = np.array([m.stamp_s - t_new for m in ms])  # (n,)
        design = np.column_stack([np.ones_like(tau), tau, 0.5 * tau * tau])  # (n, 3)
        weights = np.linalg.pinv(design)  # (3, n): rows give p0, v, a
        weights[0] = 0.0
        weights[0, -1] = 1.0  # position = newest measurement
        positions = np.stack([m.position_world for m in ms])  # (n, 3)
        coeffs = weights @ positions  # (3, 3)
        cov = np.zeros((9, 9))
        for i, m in enumerate(ms):
            w = weights[:, i][:, None]  # (3, 1)
            cov += np.kron(w @ w.T, m.covariance_world)
        return BallEstimate(coeffs[0], coeffs[1], coeffs[2], cov, t_new, self._used)

    def update(self, stamp_s: float, measurement: Measurement | None) -> BallEstimate | None:
        c = self.config
        _check_stamp(self._stamp, stamp_s)
        if self._stamp is not None and stamp_s - self._stamp > c.max_gap_s:
            self.reset()
        self._stamp = stamp_s
        if measurement is None:
            self._misses += 1
            if self._misses > c.max_misses:
                self.reset()
                return None
            return self.predict(stamp_s)
        self._misses = 0
        self._used += 1
        self._window.append(measurement)
        if len(self._window) < c.window_frames:
            return None
        self._last = self._fit()
        return self._last


ESTIMATORS = ("kf", "finite-diff", "pendulum")
"""Estimator kinds of ``make_estimator`` and ``PipelineConfig.estimator``."""


def make_estimator(
    kind: Literal["kf", "finite-diff", "pendulum"] = "kf",
    config: object | None = None,
) -> BallEstimator:
    """The estimator named kind: "kf" (default, constant acceleration), "finite-diff"
    (paper 003) or "pendulum" (``perception.pendulum.PendulumBallTracker``, a
    ``PendulumTrackerConfig``)."""
    if kind == "kf":
        if config is not None and not isinstance(config, TrackerConfig):
            raise ValueError("make_estimator: kind='kf' takes a TrackerConfig")
        return KalmanBallTracker(config or TrackerConfig())
    if kind == "finite-diff":
        if config is not None and not isinstance(config, FiniteDifferenceConfig):
            raise ValueError("make_estimator: kind='finite-diff' takes a FiniteDifferenceConfig")
        return FiniteDifferenceEstimator(config or FiniteDifferenceConfig())
    if kind == "pendulum":
        from perception.pendulum import PendulumBallTracker, PendulumTrackerConfig

        if config is not None and not isinstance(config, PendulumTrackerConfig):
            raise ValueError("make_estimator: kind='pendulum' takes a PendulumTrackerConfig")
        return PendulumBallTracker(config or PendulumTrackerConfig())
    raise ValueError(f"kind={kind!r}: allowed values are {', '.join(map(repr, ESTIMATORS))}")
