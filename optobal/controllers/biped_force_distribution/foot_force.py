"""The per-foot force layer (ours, not the paper's): the ground wrench from the ankle
force/torque sensor, and the admittance that moves each foot's pose reference until the
measured wrench equals the distributed one."""

from __future__ import annotations

import numpy as np

from optobal.runs.units import GRAVITY_M_S2


def ground_wrench_from_ankle_sensor(
    sensor_force_n: np.ndarray,
    sensor_torque_n_m: np.ndarray,
    sensor_rotation: np.ndarray,
    sensor_pos_m: np.ndarray,
    sole_pos_m: np.ndarray,
    foot_mass_kg: float,
    foot_com_m: np.ndarray,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Ground reaction wrench on a foot, about its sole centre, from the ankle F/T sensor.

    Not an equation of the paper: the quasi-static balance of the foot below the sensor.
    MuJoCo's force/torque sensors report the wrench that the parent body (the ankle link)
    exerts on the sensor's body (the foot), in the site frame, about the site. The foot's
    acceleration is neglected (it stands still in double support).

    Args:
        sensor_force_n, sensor_torque_n_m: sensor readings (3,) in the site frame.
        sensor_rotation: site orientation in the world (3, 3).
        sensor_pos_m, sole_pos_m, foot_com_m: world positions (3,) [m].
        foot_mass_kg: mass below the sensor [kg].

    Returns:
        [f, n] (6,): ground force on the foot and moment about the sole centre, world axes.
    """
    r = np.asarray(sensor_rotation, dtype=float).reshape(3, 3)
    f_parent = r @ sensor_force_n
    n_parent = r @ sensor_torque_n_m
    weight = np.array([0.0, 0.0, -foot_mass_kg * gravity_m_s2])
    f_ground = -f_parent - weight
    n_ground = (
        -n_parent
        - np.cross(np.asarray(sensor_pos_m) - sole_pos_m, f_parent)
        - np.cross(np.asarray(foot_com_m) - sole_pos_m, weight)
    )
    return np.concatenate([f_ground, n_ground])


def admittance_step(
    offset: np.ndarray,
    wrench_measured: np.ndarray,
    wrench_desired: np.ndarray,
    compliance: np.ndarray,
    leak_1_s: float,
    dt_s: float,
    limit: np.ndarray,
) -> np.ndarray:
    """One Euler step of the per-foot force controller (compliance over position control).

    offset' = C (u_meas - u_des) - leak * offset, clipped to +-limit per axis.

    The offset is the foot pose reference relative to the trunk, [dp, dtheta] (6,) in world
    axes. Sign: moving a held foot by +d pushes it into the ground along +d, so the ground
    reaction changes by -k d; the update above therefore drives u_meas toward u_des.

    Args:
        offset: current offset (6,) [m, rad].
        wrench_measured, wrench_desired: ground wrench on the foot (6,) [N, N m].
        compliance: C per axis (6,) [m/(N s), rad/(N m s)].
        leak_1_s: return rate toward zero offset [1/s].
        dt_s: step [s].
        limit: per-axis bound (6,) [m, rad].
    """
    rate = compliance * (np.asarray(wrench_measured) - wrench_desired) - leak_1_s * offset
    return np.clip(offset + dt_s * rate, -limit, limit)
