"""Predictions from a ball estimate: time to reach a plane (paper 003 eq. 15) and threat.

Paper 003 eq. 15: t_B = |x_p - x_B| / v, the distance to the robot over the ball's speed.
Reading: the distance is measured along the plane's normal and the ball is extrapolated
with the filter's constant-acceleration model p(t) = p + v t + a t^2 / 2 (with
``use_acceleration=False``: constant velocity, eq. 15 literally). The uncertainty of t_B
and of the velocity at the plane is propagated from the estimate's 9x9 covariance by
linearisation (implicit-function derivative of the crossing condition).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.tracker import BallEstimate

__all__ = ["ClosestApproach", "PlaneCrossing", "closest_approach", "threat", "time_to_plane"]


@dataclass(frozen=True, eq=False)
class PlaneCrossing:
    """When and how the ball reaches a plane.

    time_s: predicted time from the estimate's stamp to the crossing (t_B, eq. 15) [s];
    time_sigma_s [s]; position (3,) [m]; velocity (3,) [m/s] and velocity_covariance
    (3, 3) at the crossing; stamp_s: absolute predicted crossing stamp [s].
    """

    time_s: float
    time_sigma_s: float
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    velocity_covariance: NDArray[np.float64]
    stamp_s: float


def _unit(normal: Sequence[float]) -> NDArray[np.float64]:
    n = np.asarray(normal, dtype=np.float64)
    norm = float(np.linalg.norm(n))
    if not (norm > 0.0 and math.isfinite(norm)):
        raise ValueError(f"plane_normal={list(n)}: must be a finite non-zero vector")
    return n / norm


def time_to_plane(
    estimate: BallEstimate,
    plane_point: Sequence[float],
    plane_normal: Sequence[float],
    use_acceleration: bool = True,
    max_time_s: float = 5.0,
) -> PlaneCrossing | None:
    """First future crossing of the plane through plane_point with plane_normal; None if
    the predicted path does not reach it within max_time_s."""
    n = _unit(plane_normal)
    p, v = estimate.position, estimate.velocity
    a = estimate.acceleration if use_acceleration else np.zeros(3)
    s0 = float(n @ (p - np.asarray(plane_point, dtype=np.float64)))
    s1 = float(n @ v)
    s2 = 0.5 * float(n @ a)
    if s0 == 0.0:
        t = 0.0
    else:
        roots: list[float] = []
        if abs(s2) < 1e-12:
            if s1 != 0.0:
                roots = [-s0 / s1]
        else:
            disc = s1 * s1 - 4.0 * s2 * s0
            if disc >= 0.0:
                sq = math.sqrt(disc)
                # numerically stable roots
                q = -0.5 * (s1 + math.copysign(sq, s1)) if s1 != 0.0 else -0.5 * sq
                roots = [q / s2] + ([s0 / q] if q != 0.0 else [])
        future = [r for r in roots if 0.0 <= r <= max_time_s]
        if not future:
            return None
        t = min(future)
    rate = s1 + 2.0 * s2 * t  # d s / d t at the crossing
    # ds/dx for x = (p, v, a): (n, n t, n t^2 / 2); dt/dx = -(ds/dx) / (ds/dt)
    ds_dx = np.concatenate([n, n * t, n * (0.5 * t * t if use_acceleration else 0.0)])
    cov = estimate.covariance
    if abs(rate) > 1e-9:
        dt_dx = -ds_dx / rate
        time_var = float(dt_dx @ cov @ dt_dx)
    else:
        dt_dx = np.zeros(9)
        time_var = math.inf
    v_cross = v + a * t
    # d v_cross / d x = [0, I, t I] + a dt/dx^T
    jac = np.hstack([np.zeros((3, 3)), np.eye(3), np.eye(3) * (t if use_acceleration else 0.0)])
    jac = jac + np.outer(a, dt_dx)
    return PlaneCrossing(
        time_s=t,
        time_sigma_s=math.sqrt(max(time_var, 0.0)),
        position=p + v * t + 0.5 * a * t * t,
        velocity=v_cross,
        velocity_covariance=jac @ cov @ jac.T,
        stamp_s=estimate.stamp_s + t,
    )


@dataclass(frozen=True, eq=False)
class ClosestApproach:
    """Closest predicted approach to a point within a horizon: distance [m], time from the
    estimate [s], position (3,) [m] and the position sigma toward the point [m]."""

    distance_m: float
    time_s: float
    position: NDArray[np.float64]
    sigma_m: float


def closest_approach(
    estimate: BallEstimate, centre: Sequence[float], horizon_s: float,
    use_acceleration: bool = True, steps: int = 200,
) -> ClosestApproach:
    """Closest approach of the predicted (constant-acceleration) path to centre."""
    if not (horizon_s > 0.0 and math.isfinite(horizon_s)):
        raise ValueError(f"horizon_s={horizon_s}: allowed range is (0, inf)")
    c = np.asarray(centre, dtype=np.float64)
    t = np.linspace(0.0, horizon_s, steps + 1)
    a = estimate.acceleration if use_acceleration else np.zeros(3)
    path = estimate.position + np.outer(t, estimate.velocity) + 0.5 * np.outer(t * t, a)
    dist = np.linalg.norm(path - c, axis=1)
    i = int(np.argmin(dist))
    ti = float(t[i])
    jac = np.hstack([np.eye(3), np.eye(3) * ti, np.eye(3) * (0.5 * ti * ti)])
    pos_cov = jac @ estimate.covariance @ jac.T
    direction = (path[i] - c) / dist[i] if dist[i] > 0.0 else np.array([1.0, 0.0, 0.0])
    sigma = math.sqrt(max(float(direction @ pos_cov @ direction), 0.0))
    return ClosestApproach(float(dist[i]), ti, path[i], sigma)


def threat(
    estimate: BallEstimate, centre: Sequence[float], radius: float, horizon_s: float,
    n_sigma: float = 0.0, use_acceleration: bool = True,
) -> bool:
    """Whether the predicted path passes within radius [m] (+ n_sigma position sigmas) of
    centre within horizon_s [s] of the estimate's stamp."""
    if not (radius > 0.0):
        raise ValueError(f"radius={radius}: allowed range is > 0")
    if n_sigma < 0.0:
        raise ValueError(f"n_sigma={n_sigma}: allowed range is >= 0")
    ca = closest_approach(estimate, centre, horizon_s, use_acceleration)
    return ca.distance_m <= radius + n_sigma * ca.sigma_m
