"""Paper 004's force distribution as pure functions, one per equation.

Foot wrenches are the wrench that the ground exerts on each foot, about its sole centre,
in world axes: u = [f_R, n_R, f_L, n_L] (12,), as in eq. 4-5. K of eq. 7 maps them to the
CoM wrench u_c = [f_C, n_B]; the optimal weighted distribution (eq. 51-52) inverts K.
"""

from __future__ import annotations

import numpy as np

from .params import TABLE1_WEIGHTS, validate_weights


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix [v x] (3, 3): skew(a) @ b == np.cross(a, b)."""
    x, y, z = np.asarray(v, dtype=float).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def foot_to_com_matrix(
    right_foot_from_com_m: np.ndarray, left_foot_from_com_m: np.ndarray
) -> np.ndarray:
    """K of eq. 7 (the matrix form of eq. 20-25): u_c = K u.

    Args:
        right_foot_from_com_m: x_Rc, right sole centre minus CoM (3,) [m].
        left_foot_from_com_m: x_Lc, left sole centre minus CoM (3,) [m].

    Returns:
        K (6, 12): [[I3, 0, I3, 0], [[x_Rc x], I3, [x_Lc x], I3]], mapping the foot wrenches
        u = [f_R, n_R, f_L, n_L] to the CoM force f_C and the moment n_B about the CoM.
    """
    eye = np.eye(3)
    zero = np.zeros((3, 3))
    return np.block(
        [
            [eye, zero, eye, zero],
            [skew(right_foot_from_com_m), eye, skew(left_foot_from_com_m), eye],
        ]
    )  # (6, 12)


def distribute_wrench(
    k_matrix: np.ndarray,
    com_wrench: np.ndarray,
    weights: np.ndarray | tuple[float, ...] = TABLE1_WEIGHTS,
) -> np.ndarray:
    """Optimal weighted force distribution, eq. 51-52: u = W^2 K^T (K W^2 K^T)^-1 u_c.

    u is the minimiser of ||W^-1 u||^2 subject to K u = u_c, W = diag(w1..w12): a small
    weight makes that component expensive (Table 1: foot yaw moments w6 = w12 = 0.01).

    Args:
        k_matrix: K of eq. 7 (6, 12).
        com_wrench: u_c = [f_C, n_B] (6,) [N, N m].
        weights: w1..w12, each > 0.

    Returns:
        u = [f_R, n_R, f_L, n_L] (12,) [N, N m].
    """
    w_sq = validate_weights(weights) ** 2  # diag(W^2) (12,)
    k = np.asarray(k_matrix, dtype=float)
    kw2 = k * w_sq  # K W^2 (6, 12)
    gram = kw2 @ k.T  # K W^2 K^T (6, 6)
    return kw2.T @ np.linalg.solve(gram, np.asarray(com_wrench, dtype=float))


def wrench_at_origin(
    com_m: np.ndarray, com_force_n: np.ndarray, body_moment_n_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about the origin, eq. 14-19 (body point taken at the CoM).

    f_0 = f_C, n_0 = p_C x f_C + n_B.  Args in one frame [m, N, N m]; returns (f_0, n_0).
    """
    f_c = np.asarray(com_force_n, dtype=float)
    return f_c.copy(), np.cross(np.asarray(com_m, dtype=float), f_c) + body_moment_n_m


def foot_wrenches_at_origin(
    right_sole_m: np.ndarray, left_sole_m: np.ndarray, foot_wrenches: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Sum of the foot wrenches about the origin (eq. 20-25 referred to the origin).

    Args:
        right_sole_m, left_sole_m: sole centres relative to the origin (3,) [m].
        foot_wrenches: u = [f_R, n_R, f_L, n_L] (12,).
    Returns:
        (f_0, n_0) (3,), (3,).
    """
    u = np.asarray(foot_wrenches, dtype=float)
    f0 = u[0:3] + u[6:9]
    n0 = np.cross(right_sole_m, u[0:3]) + u[3:6] + np.cross(left_sole_m, u[6:9]) + u[9:12]
    return f0, n0


def zmp_from_wrench(force_at_origin_n: np.ndarray, moment_at_origin_n_m: np.ndarray) -> np.ndarray:
    """ZMP on the ground plane through the origin, eq. 26-27.

    ZMP_x = -n_0y / f_0z, ZMP_y = n_0x / f_0z.

    Raises:
        ValueError: f_0z <= 0 (no support force: the ZMP does not exist).
    """
    f0z = float(force_at_origin_n[2])
    if not f0z > 0.0:
        raise ValueError(f"f_0z must be > 0 for a ZMP to exist, got {f0z!r} N")
    return np.array([-moment_at_origin_n_m[1] / f0z, moment_at_origin_n_m[0] / f0z])
