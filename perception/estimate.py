"""The ball estimate every estimator returns, the estimator protocol, and the
constant-acceleration motion model that extrapolates an estimate between stamps.

``BallEstimate`` and ``BallEstimator`` are what the pipeline and the predictions need from
an estimator (``tracker``, ``kalman_tracker``, ``finite_difference``, ``pendulum``); the
(9, 9) transition F and white-jerk process noise Q of the constant-acceleration model of
(p, v, a) are shared by the Kalman tracker and the finite-difference estimator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from perception.geometry import Measurement

__all__ = [
    "BallEstimate",
    "BallEstimator",
    "constant_acceleration_transition",
    "white_jerk_process_noise",
]

_I3 = np.eye(3)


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


def _check_stamp(last: float | None, stamp_s: float) -> None:
    """Raise ValueError unless stamp_s is finite and not before the last stamp seen."""
    if not math.isfinite(stamp_s):
        raise ValueError(f"stamp_s={stamp_s!r}: must be finite")
    if last is not None and stamp_s < last:
        raise ValueError(f"stamp_s={stamp_s} is before the previous stamp {last}: must not "
                         "decrease")
