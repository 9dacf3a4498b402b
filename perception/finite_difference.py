"""Paper 003's estimator (``"finite-diff"``): velocity and acceleration by differences.

Paper 003 section III-A computes the velocity v and acceleration a "over a sequence of five
consecutive frames"; ``FiniteDifferenceEstimator`` is that estimator (reading: velocity and
acceleration of the least-squares quadratic through the last five measured positions,
evaluated at the newest stamp, which for even stamps is the five-point finite-difference
stencil and is exact for constant acceleration; position = newest measurement). dt comes
from the stamps; through missed frames it predicts with constant acceleration.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from perception.estimate import BallEstimate, _check_stamp, _extrapolate
from perception.geometry import Measurement

__all__ = ["FiniteDifferenceConfig", "FiniteDifferenceEstimator"]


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
