"""Six-dimensional force decoupling (paper 000, section 2), as pure functions.

Frames: {B} has its origin at the CoM and the world's orientation (sec. 2.2: "the
orientation of the four coordinates is identical"), so body-frame vectors here are
world-axis vectors measured from the CoM. A wrench is [F_x, F_y, F_z, T_x, T_y, T_z]
[N, N m]; T is about the CoM. Ground reaction forces (GRF) are forces of the ground on
the feet, stacked for the stance diagonal as [F_i, F_i+2] (6,) (eq. 5).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from optobal.runs.units import GRAVITY_M_S2

from .params import VmcGains

#: Which virtual force is left passive: "x" for the trot (eq. 10-11), "y" inside the
#: region-intervention area N (eq. 31-32).
PassiveAxis = Literal["x", "y"]
PASSIVE_AXES: tuple[str, str] = ("x", "y")


def skew(v: np.ndarray) -> np.ndarray:
    """^B D_i of eq. 6: the cross-product matrix of a foot position d, D f == d x f (3, 3)."""
    x, y, z = np.asarray(v, dtype=float).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def com_vmc_wrench(
    position_m: np.ndarray,
    velocity_m_s: np.ndarray,
    angles_rad: np.ndarray,
    angular_velocity_rad_s: np.ndarray,
    position_desired_m: np.ndarray,
    velocity_desired_m_s: np.ndarray,
    angles_desired_rad: np.ndarray,
    angular_velocity_desired_rad_s: np.ndarray,
    gains: VmcGains,
    mass_kg: float,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Virtual model control on the CoM, eq. 3 (as reconstructed in READINGS.md).

    F = K_p (P_d - P) + B_p (V_d - V) + [0, 0, m g]
    T = K_theta (Phi_d - Phi) + B_theta (w_d - w)

    Args: world-frame position [m], velocity [m/s], roll-pitch-yaw angles [rad] and
    angular velocity [rad/s] of the body, and their desired values; Table II gains;
    m [kg] (the whole robot; eq. 3 amends it for a payload).

    Returns:
        ^B F_CoM (6,) [N, N m] (world axes = body axes, see the module docstring).
    """
    g = gains
    kp = np.array([g.k_px, g.k_py, g.k_pz])
    bp = np.array([g.b_px, g.b_py, g.b_pz])
    kt = np.array([g.k_thx, g.k_thy, g.k_thz])
    bt = np.array([g.b_thx, g.b_thy, g.b_thz])
    force = kp * (np.asarray(position_desired_m) - position_m) + bp * (
        np.asarray(velocity_desired_m_s) - velocity_m_s
    )
    force[2] += mass_kg * gravity_m_s2
    torque = kt * (np.asarray(angles_desired_rad) - angles_rad) + bt * (
        np.asarray(angular_velocity_desired_rad_s) - angular_velocity_rad_s
    )
    return np.concatenate([force, torque])


def decoupling_matrix(foot_i_m: np.ndarray, foot_j_m: np.ndarray) -> np.ndarray:
    """M1 of eq. 6: ^B F_CoM = M1 ^W F_foot for the stance diagonal (i, i+2).

    M1 = [[I, I], [D_i, D_i+2]] with D the cross-product matrix of each foot's position
    relative to the CoM. Its rank is 5 for any two distinct feet: the squeezing force
    along the line between the feet, F_i = -F_i+2 = lambda (d_i+2 - d_i), is in its null
    space (sec. 2.3: "the maximum rank of M1 is five").

    Args:
        foot_i_m, foot_j_m: contact points of feet i and i+2 in {B} (3,) [m].

    Returns:
        (6, 6).
    """
    eye = np.eye(3)
    return np.block([[eye, eye], [skew(foot_i_m), skew(foot_j_m)]])


def amended_matrix(m1: np.ndarray, passive: PassiveAxis = "x") -> np.ndarray:
    """M1 with the amendment of eq. 11 (passive x) or its y analogue (eq. 31-32).

    I_i+2 becomes diag(-1, 1, 1) (x passive) or diag(1, -1, 1) (y passive); with the
    matching row of ^B F_CoM set to zero (eq. 10 / eq. 31), that row reads
    F_i - F_i+2 = 0 along the passive axis: both feet push equally along it. The
    amended matrix has rank 6 whenever the feet differ along the passive axis.

    Raises:
        ValueError: ``passive`` is not "x" or "y".
    """
    if passive not in PASSIVE_AXES:
        raise ValueError(f"passive must be one of {PASSIVE_AXES}, got {passive!r}")
    axis = PASSIVE_AXES.index(passive)
    out = np.array(m1, dtype=float, copy=True)
    out[axis, 3 + axis] = -1.0
    return out


def passive_wrench(wrench: np.ndarray, passive: PassiveAxis = "x") -> np.ndarray:
    """^B F_CoM with the passive virtual force zeroed: eq. 10 (x) or eq. 31 (y)."""
    if passive not in PASSIVE_AXES:
        raise ValueError(f"passive must be one of {PASSIVE_AXES}, got {passive!r}")
    out = np.array(wrench, dtype=float, copy=True)
    out[PASSIVE_AXES.index(passive)] = 0.0
    return out


def ground_reaction_forces(
    foot_i_m: np.ndarray,
    foot_j_m: np.ndarray,
    wrench: np.ndarray,
    passive: PassiveAxis = "x",
) -> np.ndarray:
    """Eq. 9 with the amendment of eq. 10-11 (or eq. 31): ^W F_foot = M1'^-1 ^B F_CoM'.

    The result realises every component of ``wrench`` except the passive force, which
    comes out as F_passive' = F_i + F_i+2 (eq. 13), with F_i = F_i+2 along that axis.

    Args:
        foot_i_m, foot_j_m: stance-foot contact points in {B} (3,) [m].
        wrench: desired ^B F_CoM (6,) [N, N m] (its passive component is ignored).
        passive: "x" (trot, eq. 10) or "y" (inside the region N, eq. 31).

    Returns:
        [F_i, F_i+2] (6,) [N].
    """
    m1 = amended_matrix(decoupling_matrix(foot_i_m, foot_j_m), passive)
    return np.linalg.solve(m1, passive_wrench(wrench, passive))


def stance_torques(jacobian: np.ndarray, grf_n: np.ndarray) -> np.ndarray:
    """Eq. 12: tau_i = -^B J_i^T ^W F_foot_i: the leg pushes the ground with -F (3,) [N m].

    Args:
        jacobian: d(foot position)/d(leg joints) in world axes (3, 3) [m/rad].
        grf_n: ground reaction force on foot i (3,) [N].
    """
    return -np.asarray(jacobian).T @ np.asarray(grf_n)


def swing_torques(jacobian: np.ndarray, foot_force_n: np.ndarray) -> np.ndarray:
    """Eq. 29: tau_i = ^B J_i^T ^B F_fvmc_i, the foot VMC force made joint torques (3,)."""
    return np.asarray(jacobian).T @ np.asarray(foot_force_n)


def wrench_of_forces(foot_i_m: np.ndarray, foot_j_m: np.ndarray, grf_n: np.ndarray) -> np.ndarray:
    """The CoM wrench that two foot forces produce, eq. 6 forward: M1 [F_i, F_i+2] (6,)."""
    return decoupling_matrix(foot_i_m, foot_j_m) @ np.asarray(grf_n)
