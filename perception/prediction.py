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

from perception.pendulum import GRAVITY_MPS2, PendulumBallEstimate, propagate_pendulum
from perception.tracker import BallEstimate

__all__ = [
    "GRAVITY_MPS2",
    "ClosestApproach",
    "PlaneCrossing",
    "closest_approach",
    "threat",
    "time_to_plane",
    "time_to_plane_pendulum",
    "time_to_plane_tracked",
    "time_to_plane_model",
]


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




def _pendulum_crossing_times(
    states: NDArray[np.float64], n: NDArray[np.float64], point: NDArray[np.float64],
    rod_length_m: float, gravity: float, max_time_s: float, dt_s: float,
) -> NDArray[np.float64]:
    """Crossing times (K,) of K pendulum states (K, 6) = (p, v); NaN where none."""
    p, v = states[:, :3], states[:, 3:]
    speed = np.linalg.norm(v, axis=1)
    vh = np.linalg.norm(v[:, :2], axis=1)
    ok = (speed > 1e-6) & (vh > 1e-9)
    e = np.zeros_like(p)
    e[ok, :2] = v[ok, :2] / vh[ok, None]  # horizontal direction of the swing plane
    theta = np.where(ok, np.arctan2(v[:, 2], np.where(ok, vh, 1.0)), 0.0)
    omega = np.where(ok, speed / rod_length_m, 0.0)
    z = np.array([0.0, 0.0, 1.0])
    # pivot: one rod length from the ball, perpendicular to v, in the vertical plane of v
    pivot = p + rod_length_m * (np.cos(theta)[:, None] * z - np.sin(theta)[:, None] * e)

    def dist(th: NDArray) -> NDArray:
        pos = pivot + rod_length_m * (np.sin(th)[:, None] * e - np.cos(th)[:, None] * z)
        return (pos - point) @ n

    k = gravity / rod_length_m
    out = np.full(len(states), np.nan)
    s_prev = dist(theta)
    out[ok & (s_prev == 0.0)] = 0.0
    active = ok & (s_prev > 0.0)
    t = 0.0
    while np.any(active) and t < max_time_s:
        # RK4 on theta'' = -(g / L) sin(theta)
        k1t, k1w = omega, -k * np.sin(theta)
        k2t, k2w = omega + 0.5 * dt_s * k1w, -k * np.sin(theta + 0.5 * dt_s * k1t)
        k3t, k3w = omega + 0.5 * dt_s * k2w, -k * np.sin(theta + 0.5 * dt_s * k2t)
        k4t, k4w = omega + dt_s * k3w, -k * np.sin(theta + dt_s * k3t)
        theta = theta + dt_s / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t)
        omega = omega + dt_s / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
        s_new = dist(theta)
        hit = active & (s_new <= 0.0)
        out[hit] = t + dt_s * s_prev[hit] / (s_prev[hit] - s_new[hit])
        active &= ~hit
        s_prev = s_new
        t += dt_s
    return out


def time_to_plane_pendulum(
    estimate: BallEstimate,
    plane_point: Sequence[float],
    plane_normal: Sequence[float],
    rod_length_m: float,
    gravity_mps2: float = GRAVITY_MPS2,
    max_time_s: float = 2.0,
    dt_s: float = 0.001,
    with_uncertainty: bool = True,
) -> PlaneCrossing | None:
    """t_B of eq. 15 for a pendulum impactor: a prior that the ball hangs on a rod of
    rod_length_m [m] from a fixed pivot and swings in a vertical plane under gravity.

    The estimate's velocity fixes the swing plane (vertical, containing v), the rod (one
    rod length away, perpendicular to v) and the angular state (theta from the elevation
    of v, omega = |v| / L); theta'' = -(g / L) sin(theta) is integrated (RK4, dt_s) to the
    first crossing of the plane. The estimated acceleration is not used: the tangential
    acceleration of a pendulum decays toward the bottom, which biases a constant-
    acceleration extrapolation early (docs/perception.md). Sigma and the velocity
    covariance at the crossing are propagated from the (p, v) covariance by finite
    differences (skipped, NaN, when with_uncertainty=False); the velocity covariance at
    the crossing is the estimate's own (not propagated). None when the modelled swing
    does not reach the plane within max_time_s (too little energy, moving away).
    """
    if not (math.isfinite(rod_length_m) and rod_length_m > 0.0):
        raise ValueError(f"rod_length_m={rod_length_m!r}: must be finite and > 0")
    if not (math.isfinite(gravity_mps2) and gravity_mps2 > 0.0):
        raise ValueError(f"gravity_mps2={gravity_mps2!r}: must be finite and > 0")
    if not (0.0 < dt_s <= 0.05):
        raise ValueError(f"dt_s={dt_s!r}: allowed range is (0, 0.05] s")
    n = _unit(plane_normal)
    point = np.asarray(plane_point, dtype=np.float64)
    x0 = np.concatenate([estimate.position, estimate.velocity])
    if with_uncertainty:
        steps = np.concatenate([np.full(3, 1e-4), np.full(3, 1e-4)])
        states = np.vstack([x0, x0 + np.diag(steps)])
    else:
        states = x0[None]
    times = _pendulum_crossing_times(states, n, point, rod_length_m, gravity_mps2,
                                     max_time_s, dt_s)
    t = float(times[0])
    if not math.isfinite(t):
        return None
    # the state at the crossing from one more (short) integration of the nominal swing
    speed = float(np.linalg.norm(estimate.velocity))
    vh = float(np.linalg.norm(estimate.velocity[:2]))
    e = np.array([estimate.velocity[0] / vh, estimate.velocity[1] / vh, 0.0])
    theta0 = math.atan2(float(estimate.velocity[2]), vh)
    zed = np.array([0.0, 0.0, 1.0])
    pivot = estimate.position + rod_length_m * (math.cos(theta0) * zed - math.sin(theta0) * e)
    # integrate the nominal swing to the crossing time for the state there
    theta, omega, tt = theta0, speed / rod_length_m, 0.0
    k = gravity_mps2 / rod_length_m
    while tt < t - 1e-12:
        h = min(dt_s, t - tt)
        k1t, k1w = omega, -k * math.sin(theta)
        k2t, k2w = omega + 0.5 * h * k1w, -k * math.sin(theta + 0.5 * h * k1t)
        k3t, k3w = omega + 0.5 * h * k2w, -k * math.sin(theta + 0.5 * h * k2t)
        k4t, k4w = omega + h * k3w, -k * math.sin(theta + h * k3t)
        theta += h / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t)
        omega += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
        tt += h
    position = pivot + rod_length_m * (math.sin(theta) * e - math.cos(theta) * zed)
    velocity = rod_length_m * omega * (math.cos(theta) * e + math.sin(theta) * zed)
    if with_uncertainty:
        dt_dx = (times[1:] - t) / steps
        if np.all(np.isfinite(dt_dx)):
            cov6 = estimate.covariance[:6, :6]
            sigma = math.sqrt(max(float(dt_dx @ cov6 @ dt_dx), 0.0))
        else:
            sigma = math.inf
        # not propagated: the estimate's own velocity covariance (an approximation)
        vel_cov = estimate.covariance[3:6, 3:6].copy()
    else:
        sigma = math.nan
        vel_cov = np.full((3, 3), np.nan)
    return PlaneCrossing(
        time_s=t, time_sigma_s=sigma, position=position, velocity=velocity,
        velocity_covariance=vel_cov, stamp_s=estimate.stamp_s + t,
    )


def time_to_plane_tracked(
    estimate: PendulumBallEstimate,
    plane_point: Sequence[float],
    plane_normal: Sequence[float],
    max_time_s: float = 2.0,
    dt_s: float = 0.002,
) -> PlaneCrossing | None:
    """t_B of eq. 15 along the tracked pendulum's own dynamics (``perception.pendulum``):
    the estimate's (p, v, pivot) is integrated (RK4, dt_s) to the first crossing of the
    plane, linearly interpolated between steps. Sigma of t_B and the velocity covariance at
    the crossing come from the (p, v, pivot) covariance, by finite differences of the same
    integration (nine perturbed states integrated alongside). None when the swing does not
    reach the plane within max_time_s."""
    if not isinstance(estimate, PendulumBallEstimate):
        raise TypeError("time_to_plane_tracked needs a PendulumBallEstimate (estimator "
                        "'pendulum')")
    if not (0.0 < dt_s <= 0.05):
        raise ValueError(f"dt_s={dt_s!r}: allowed range is (0, 0.05] s")
    n = _unit(plane_normal)
    point = np.asarray(plane_point, dtype=np.float64)
    x0 = estimate.pendulum_state
    eps = 1e-6
    x = np.vstack([x0[None], x0[None] + eps * np.eye(9)])  # (10, 9)
    s_prev = (x[:, :3] - point) @ n
    times = np.full(len(x), np.nan)
    vel = np.full((len(x), 3), np.nan)
    times[s_prev <= 0.0] = 0.0
    vel[s_prev <= 0.0] = x[s_prev <= 0.0, 3:6]
    active = s_prev > 0.0
    t = 0.0
    g = estimate.gravity_mps2
    while np.any(active) and t < max_time_s:
        x_new = propagate_pendulum(x, dt_s, g, max_step_s=dt_s)
        s_new = (x_new[:, :3] - point) @ n
        hit = active & (s_new <= 0.0)
        if np.any(hit):
            f = s_prev[hit] / (s_prev[hit] - s_new[hit])
            times[hit] = t + dt_s * f
            vel[hit] = x[hit, 3:6] + f[:, None] * (x_new[hit, 3:6] - x[hit, 3:6])
        active &= ~hit
        x, s_prev = x_new, s_new
        t += dt_s
    if not math.isfinite(times[0]):
        return None
    cov = estimate.state_covariance
    dt_dx = (times[1:] - times[0]) / eps
    dv_dx = (vel[1:] - vel[0]).T / eps  # (3, 9)
    if np.all(np.isfinite(dt_dx)):
        sigma = math.sqrt(max(float(dt_dx @ cov @ dt_dx), 0.0))
        vel_cov = dv_dx @ cov @ dv_dx.T
    else:
        sigma, vel_cov = math.inf, np.full((3, 3), np.inf)
    t0 = float(times[0])
    position = propagate_pendulum(x0[None], t0, g, max_step_s=dt_s)[0, :3]
    return PlaneCrossing(time_s=t0, time_sigma_s=sigma, position=position, velocity=vel[0],
                         velocity_covariance=vel_cov, stamp_s=estimate.stamp_s + t0)


def time_to_plane_model(
    estimate: BallEstimate, plane_point: Sequence[float], plane_normal: Sequence[float],
) -> PlaneCrossing | None:
    """t_B of eq. 15 with the estimator's own motion model: the tracked pendulum
    (``time_to_plane_tracked``) for a ``PendulumBallEstimate``, else the constant-
    acceleration path (``time_to_plane``)."""
    if isinstance(estimate, PendulumBallEstimate):
        return time_to_plane_tracked(estimate, plane_point, plane_normal)
    return time_to_plane(estimate, plane_point, plane_normal)
