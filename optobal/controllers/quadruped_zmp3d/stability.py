"""Tumbling moments about the supporting diagonal (paper 002, eq. 1 and 37)."""

from __future__ import annotations

import numpy as np

from optobal.runs.units import GRAVITY_M_S2


def diagonal_axis(foot_a_m: np.ndarray, foot_b_m: np.ndarray) -> np.ndarray:
    """Unit vector e_ab from foot a to foot b (3,)."""
    d = np.asarray(foot_b_m, float) - np.asarray(foot_a_m, float)
    n = float(np.linalg.norm(d))
    if n < 1e-12:
        raise ValueError("the two feet of a diagonal coincide")
    return d / n


def tumbling_moment(
    points_m: np.ndarray,
    accelerations_m_s2: np.ndarray,
    masses_kg: np.ndarray,
    foot_a_m: np.ndarray,
    foot_b_m: np.ndarray,
    g: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Moment of gravity and inertia forces about the diagonal a-b [N m] (eq. 37).

    M = e_ab . sum_j (P_j - P_a) x m_j (g_vec - P''_j), g_vec = (0, 0, -g): the
    gravito-inertial forces of point masses j (the paper's eq. 37 without its
    angular-momentum terms, which vanish for point masses). Positive M turns the robot
    about e_ab by the right-hand rule.

    points_m, accelerations_m_s2: (..., J, 3); masses_kg: (J,). Returns shape (...).
    """
    p = np.asarray(points_m, dtype=float)
    a = np.asarray(accelerations_m_s2, dtype=float)
    m = np.asarray(masses_kg, dtype=float)
    e = diagonal_axis(foot_a_m, foot_b_m)
    force = m[:, None] * (np.array([0.0, 0.0, -g]) - a)  # (..., J, 3)
    lever = p - np.asarray(foot_a_m, dtype=float)
    return np.einsum("...jk,k->...", np.cross(lever, force), e)


def point_mass_tumbling_moment(
    cog_m: np.ndarray,
    cog_acc_m_s2: np.ndarray,
    mass_kg: float,
    foot_a_m: np.ndarray,
    foot_b_m: np.ndarray,
    g: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Tumbling moment of the point-mass model (massless legs) [N m]: eq. 37 with the
    body alone. cog_m, cog_acc_m_s2: (..., 3)."""
    return tumbling_moment(
        np.asarray(cog_m)[..., None, :],
        np.asarray(cog_acc_m_s2)[..., None, :],
        np.array([mass_kg]),
        foot_a_m,
        foot_b_m,
        g,
    )
