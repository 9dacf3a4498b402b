"""Ball state estimators, and ``make_estimator``, which builds one by name.

Three estimators turn the 3D measurements of ``geometry`` into a ``BallEstimate``
(``estimate``) per frame, each taking dt from the stamps, so irregular and dropped frames
are handled:

- ``"kf"`` (default): ``KalmanBallTracker`` (``kalman_tracker``), a 9-state
  constant-acceleration Kalman filter with gating and track start / loss rules;
- ``"finite-diff"``: ``FiniteDifferenceEstimator`` (``finite_difference``), paper 003's
  velocity and acceleration over five consecutive frames;
- ``"pendulum"``: ``PendulumBallTracker`` (``pendulum``), an EKF on a ball that hangs from
  a fixed pivot, started by the Kalman tracker's rules.

Perception latency is not simulated here: the caller delays estimates. The estimators'
classes and the constant-acceleration model stay importable from this module.
"""

from __future__ import annotations

from typing import Literal

from perception.estimate import (
    BallEstimate,
    BallEstimator,
    constant_acceleration_transition,
    white_jerk_process_noise,
)
from perception.finite_difference import FiniteDifferenceConfig, FiniteDifferenceEstimator
from perception.kalman_tracker import KalmanBallTracker, TrackerConfig
from perception.pendulum import PendulumBallTracker, PendulumTrackerConfig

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
        if config is not None and not isinstance(config, PendulumTrackerConfig):
            raise ValueError("make_estimator: kind='pendulum' takes a PendulumTrackerConfig")
        return PendulumBallTracker(config or PendulumTrackerConfig())
    raise ValueError(f"kind={kind!r}: allowed values are {', '.join(map(repr, ESTIMATORS))}")
