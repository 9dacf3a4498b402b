"""The spherical pendulum's dynamics, shared by the pendulum tracker and the predictions.

State x = (p, v, c): ball centre p, velocity v, pivot c (world frame, z up) [m, m/s, m].
The ball moves on the sphere |p - c| = L about the pivot under gravity and the rod's
tension. With r = p - c, L^2 = r . r, twice differentiating the constraint
(r . a + v . v = 0) gives the tension and the dynamics

    p' = v,    v' = -g e_z - ((v . v - g r_z) / L^2) r,    c' = 0,

integrated by RK4 (``propagate_pendulum``). ``pendulum.PendulumBallTracker`` is the EKF on
this state; ``prediction.time_to_plane_tracked`` integrates it to a plane.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["GRAVITY_MPS2", "pendulum_acceleration", "propagate_pendulum"]

GRAVITY_MPS2 = 9.81
"""Gravity [m/s^2] of the pendulum models (world z up)."""


def pendulum_acceleration(x: NDArray[np.float64], gravity: float = GRAVITY_MPS2) -> NDArray:
    """(K, 3) acceleration of K states x (K, 9) = (p, v, c): gravity plus the rod's tension,
    v' = -g e_z - ((v . v - g r_z) / |r|^2) r with r = p - c (module docstring)."""
    r = x[:, :3] - x[:, 6:9]
    v = x[:, 3:6]
    tension = (np.einsum("ij,ij->i", v, v) - gravity * r[:, 2]) / np.einsum("ij,ij->i", r, r)
    a = -tension[:, None] * r
    a[:, 2] -= gravity
    return a


def _derivative(x: NDArray[np.float64], gravity: float) -> NDArray[np.float64]:
    d = np.zeros_like(x)
    d[:, :3] = x[:, 3:6]
    d[:, 3:6] = pendulum_acceleration(x, gravity)
    return d


def propagate_pendulum(
    x: NDArray[np.float64],
    dt_s: float | NDArray[np.float64],
    gravity: float = GRAVITY_MPS2,
    max_step_s: float = 0.01,
) -> NDArray[np.float64]:
    """States x (K, 9) after dt_s [s] (a scalar, or (K,): one per state) of the pendulum
    dynamics (RK4, the same number of steps for all, each <= max_step_s)."""
    dt = np.asarray(dt_s, dtype=np.float64)
    n = max(1, math.ceil(float(np.max(np.abs(dt))) / max_step_s))
    h = dt / n if dt.ndim == 0 else (dt / n)[:, None]
    for _ in range(n):
        k1 = _derivative(x, gravity)
        k2 = _derivative(x + 0.5 * h * k1, gravity)
        k3 = _derivative(x + 0.5 * h * k2, gravity)
        k4 = _derivative(x + h * k3, gravity)
        x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return x
