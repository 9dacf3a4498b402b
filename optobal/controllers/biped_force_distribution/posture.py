"""Paper 004's posture control (eq. 38-45) and its equivalent CoM wrench (eq. 46-50).

ZMP and CoM are expressed in the *support frame*: origin at the midpoint of the two sole
centres, world-aligned axes (paper: "with respect to the origin").
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .params import ForceDistributionParams


def clip_zmp(
    zmp_m: np.ndarray, x_limits_m: tuple[float, float], y_limits_m: tuple[float, float]
) -> np.ndarray:
    """Clip a ZMP command to its bounds, eq. 44-45: ZMP_l <= ZMP <= ZMP_u per axis [m]."""
    return np.array([np.clip(zmp_m[0], *x_limits_m), np.clip(zmp_m[1], *y_limits_m)])


class PostureCommand(NamedTuple):
    """Control inputs of the reduced model (eq. 28-33), from eq. 38-45."""

    zmp_desired_m: np.ndarray  # (2,) eq. 38-39 before clipping, support frame
    zmp_m: np.ndarray  # (2,) after clipping, eq. 44-45
    f_cz_n: float  # eq. 40
    df_cx_n: float  # eq. 42
    df_cy_n: float  # eq. 41
    n_bz_n_m: float  # eq. 43


def posture_control(
    com_m: np.ndarray,
    com_ref_m: np.ndarray,
    com_velocity_m_s: np.ndarray,
    body_angles_rad: np.ndarray,
    body_angles_ref_rad: np.ndarray,
    body_rate_rad_s: np.ndarray,
    params: ForceDistributionParams,
) -> PostureCommand:
    """Posture control law, eq. 38-43, with the ZMP limits of eq. 44-45.

    Errors are measured minus reference (e = p_C - p_C^ref):

    - f_Cz = -m (K31 e_z + K32 v_z) + m g, floored at f_cz_min_fraction m g    (40)
    - ZMP_x = p_Cx + (p_Cz m / f_Cz) (K11 e_x + K12 v_x)               (38)
    - ZMP_y = p_Cy + (p_Cz m / f_Cz) (K21 e_y + K22 v_y)               (39)
    - df_Cy = -(J_x / p_Cz) (K41 e_roll + K42 w_x)                      (41)
    - df_Cx =  (J_y / p_Cz) (K51 e_pitch + K52 w_y)                     (42)
    - n_Bz = -J_z (K61 e_yaw + K62 w_z)                                 (43)

    With eq. 28-33 these give m p''_C = -m (K e + K v) per axis and J w'_B = -J (K e + K w)
    per body axis while the ZMP is inside its limits.

    Args:
        com_m: p_C, CoM in the support frame (3,) [m]; p_Cz > 0 is the CoM height.
        com_ref_m: CoM reference (3,) [m].
        com_velocity_m_s: p'_C (3,) [m/s].
        body_angles_rad: body roll, pitch, yaw (3,) [rad].
        body_angles_ref_rad: their references (3,) [rad].
        body_rate_rad_s: body angular velocity w_B in world axes (3,) [rad/s].
        params: Table 1 parameters.

    Raises:
        ValueError: CoM height <= 0 (no inverted pendulum to control).
    """
    p = params
    com = np.asarray(com_m, dtype=float)
    e = com - com_ref_m
    v = np.asarray(com_velocity_m_s, dtype=float)
    e_ang = np.asarray(body_angles_rad, dtype=float) - body_angles_ref_rad
    w = np.asarray(body_rate_rad_s, dtype=float)
    height = float(com[2])
    if not height > 0.0:
        raise ValueError(f"CoM height p_Cz must be > 0, got {height!r} m")
    m = p.mass_kg
    f_cz = max(
        -m * (p.k31 * e[2] + p.k32 * v[2]) + m * p.gravity_m_s2,
        p.f_cz_min_fraction * m * p.gravity_m_s2,
    )
    lever = height * m / f_cz  # p_Cz m / f_Cz [s^2]
    zmp_desired = np.array(
        [
            com[0] + lever * (p.k11 * e[0] + p.k12 * v[0]),
            com[1] + lever * (p.k21 * e[1] + p.k22 * v[1]),
        ]
    )
    df_cy = -(p.inertia_x_kg_m2 / height) * (p.k41 * e_ang[0] + p.k42 * w[0])
    df_cx = (p.inertia_y_kg_m2 / height) * (p.k51 * e_ang[1] + p.k52 * w[1])
    n_bz = -p.inertia_z_kg_m2 * (p.k61 * e_ang[2] + p.k62 * w[2])
    return PostureCommand(
        zmp_desired_m=zmp_desired,
        zmp_m=clip_zmp(zmp_desired, p.zmp_x_limits_m, p.zmp_y_limits_m),
        f_cz_n=float(f_cz),
        df_cx_n=float(df_cx),
        df_cy_n=float(df_cy),
        n_bz_n_m=float(n_bz),
    )


def com_wrench(com_m: np.ndarray, command: PostureCommand) -> np.ndarray:
    """Equivalent CoM wrench u_c of eq. 46-50.

    - f_Cx = f_Cz (p_Cx - ZMP_x) / p_Cz + df_Cx     (47, read with df_Cx)
    - f_Cy = f_Cz (p_Cy - ZMP_y) / p_Cz + df_Cy     (48, read with df_Cy)
    - n_Bx = p_Cz df_Cy,  n_By = -p_Cz df_Cx        (49-50)

    Reading: the extracted eq. 47-48 print no df terms, but eq. 28-29 define df_C as the
    part of m p''_C not explained by the ZMP, and eq. 14-19 with 26-27 give
    ZMP_x = p_Cx - (p_Cz f_Cx + n_By) / f_Cz. Only with the df terms does the wrench realise
    the commanded (clipped) ZMP exactly; without them the ZMP would move by
    p_Cz df / f_Cz and eq. 44-45 would no longer bound it. A test pins this down.

    Args:
        com_m: p_C in the support frame (3,) [m].
        command: the posture control inputs (eq. 38-45).

    Returns:
        u_c = [f_Cx, f_Cy, f_Cz, n_Bx, n_By, n_Bz] (6,) [N, N m].
    """
    px, py, pz = np.asarray(com_m, dtype=float)
    c = command
    return np.array(
        [
            c.f_cz_n * (px - c.zmp_m[0]) / pz + c.df_cx_n,
            c.f_cz_n * (py - c.zmp_m[1]) / pz + c.df_cy_n,
            c.f_cz_n,
            pz * c.df_cy_n,
            -pz * c.df_cx_n,
            c.n_bz_n_m,
        ]
    )
