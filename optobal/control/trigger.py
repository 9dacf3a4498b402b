"""Time to impact and the lean trigger (paper 003, sec. III-C, eq. 15-17).

Reading of eq. (17), which the extraction prints as ``t_T = t_T`` (READINGS.md): with
``t_res`` the closed loop's measured time to reach the lean posture and ``t_B`` the
predicted time to impact, the lean is triggered at the first estimate where
``t_res >= gamma_M * t_B`` with ``0 < gamma_M < 1``. At that instant
``t_B = t_res / gamma_M > t_res``, so eq. (16) holds with the margin ``1 / gamma_M``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike


def first_arrival_time(
    distance_m: float, speed_mps: float, acceleration_mps2: float = 0.0
) -> float:
    """Smallest ``t >= 0`` with ``distance = v t + 1/2 a t^2`` [s]; ``inf`` if never.

    Constant-acceleration motion along one axis, positive toward the target. The root
    is computed as ``t = 2 d / (v + sqrt(v^2 + 2 a d))``, algebraically the smaller
    non-negative root of the quadratic, which stays exact as ``a -> 0`` (``t = d / v``)
    and avoids cancellation. No real root (a decelerating ball that stops short) or a
    receding ball that never turns back gives ``inf``.

    Args:
        distance_m: distance still to travel, >= 0 [m].
        speed_mps: velocity toward the target [m/s] (negative: moving away).
        acceleration_mps2: acceleration toward the target [m/s^2].
    """
    for name, value in (
        ("distance_m", distance_m),
        ("speed_mps", speed_mps),
        ("acceleration_mps2", acceleration_mps2),
    ):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value}")
    if distance_m < 0.0:
        raise ValueError(f"distance_m must be >= 0 [m], got {distance_m}")
    if distance_m == 0.0:
        return 0.0
    disc = speed_mps * speed_mps + 2.0 * acceleration_mps2 * distance_m
    if disc < 0.0:
        return math.inf
    denom = speed_mps + math.sqrt(disc)
    if denom <= 0.0:
        return math.inf
    return 2.0 * distance_m / denom


def time_to_impact(distance_m: float, speed_mps: float, acceleration_mps2: float = 0.0) -> float:
    """Time to impact ``t_B`` of eq. (15) [s]; ``inf`` when the ball never arrives.

    Eq. (15) is ``t_B = |x_p - x_B| / v`` (constant velocity). The filter also
    estimates an acceleration, so the constant-acceleration arrival time of
    :func:`first_arrival_time` is used; it equals eq. (15) when the acceleration is 0.

    Reference implementation (not called by the scheme's loop, which takes t_B from the
    estimator's own motion model, ``perception.prediction.time_to_plane_model``):
    ``tests/balance`` checks that the two agree for a constant-acceleration estimate.

    Args:
        distance_m: ``|x_p - x_B|``, the ball's distance to the impact point along the
            approach axis, >= 0 [m].
        speed_mps: ball velocity toward the robot along that axis [m/s].
        acceleration_mps2: ball acceleration toward the robot along that axis [m/s^2].
    """
    return first_arrival_time(distance_m, speed_mps, acceleration_mps2)


def time_to_impact_from_trajectory(times_s: ArrayLike, distances_m: ArrayLike) -> float:
    """``t_B`` (eq. 15) from a predicted trajectory: first time the distance reaches 0 [s].

    Linear interpolation between the samples that bracket the first crossing; ``inf``
    when the predicted distance never reaches 0 over the horizon.

    Reference implementation (not called by the scheme's loop, which takes t_B from the
    estimator's own motion model, ``perception.prediction.time_to_plane_model``):
    ``tests/balance`` checks that the two agree for a constant-acceleration estimate.

    Args:
        times_s: (k,) strictly increasing prediction times, relative to now [s].
        distances_m: (k,) predicted signed distance to the impact point [m]
            (positive before the impact point).
    """
    t = np.asarray(times_s, dtype=float)
    d = np.asarray(distances_m, dtype=float)
    if t.ndim != 1 or t.shape != d.shape or t.size < 1:
        raise ValueError(
            f"times_s and distances_m must be (k,) with k >= 1, got {t.shape}, {d.shape}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(d))):
        raise ValueError("times_s and distances_m must be finite")
    if np.any(np.diff(t) <= 0.0):
        raise ValueError("times_s must be strictly increasing")
    hit = np.flatnonzero(d <= 0.0)
    if hit.size == 0:
        return math.inf
    i = int(hit[0])
    if i == 0:
        return float(t[0])
    frac = d[i - 1] / (d[i - 1] - d[i])
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))


def validate_gamma_m(gamma_m: float) -> float:
    """Check the safety margin ``gamma_M`` of eq. (17): ``0 < gamma_M < 1``."""
    if not (math.isfinite(gamma_m) and 0.0 < gamma_m < 1.0):
        raise ValueError(f"gamma_M must lie in the open interval (0, 1), got {gamma_m}")
    return gamma_m


def reaches_in_time(t_res_s: float, t_b_s: float) -> bool:
    """Eq. (16) with ``t_init`` = now: the lean posture is reached before impact.

    Reference implementation (not called by the scheme's loop: the supervisor triggers on
    :func:`trigger_condition`): ``tests/scheme`` checks that eq. (16) holds at its trigger.
    """
    return t_res_s <= t_b_s


def trigger_condition(t_res_s: float, t_b_s: float, gamma_m: float) -> bool:
    """Trigger test of eq. (16)-(17) (READINGS.md reading): ``t_res >= gamma_M * t_B``.

    Evaluate at each new estimate; the lean starts at the first ``True``. A ball that
    never arrives (``t_B = inf``) never triggers.

    Args:
        t_res_s: closed-loop time to reach the lean posture from rest, >= 0 [s].
        t_b_s: predicted time to impact (eq. 15), >= 0 [s], ``inf`` allowed.
        gamma_m: safety margin, 0 < gamma_M < 1 (smaller: earlier, more conservative).
    """
    validate_gamma_m(gamma_m)
    if not (math.isfinite(t_res_s) and t_res_s >= 0.0):
        raise ValueError(f"t_res_s must be finite and >= 0 [s], got {t_res_s}")
    if math.isnan(t_b_s) or t_b_s < 0.0:
        raise ValueError(f"t_b_s must be >= 0 [s] (inf allowed), got {t_b_s}")
    if math.isinf(t_b_s):
        return False
    return t_res_s >= gamma_m * t_b_s
