"""Biped attitude control by environmental force interaction (paper 004).

Fujimoto and Kawamura, "Attitude Control Experiments of Biped Walking Robot based on
Environmental Force Interaction", AMC 1998. Equation numbers refer to that paper; the
readings of its garbled equations are in ``shared/READINGS.md`` (Paper 004).

The hierarchy of the paper's Fig. 4, as implemented here:

1. posture control (eq. 38-45): CoM position and body attitude errors -> the control
   inputs ZMP_x, ZMP_y, f_Cz, df_Cx, df_Cy, n_Bz of the reduced model (eq. 28-33);
2. equivalent CoM wrench u_c (eq. 46-50);
3. optimal weighted force distribution u = W^2 K^T (K W^2 K^T)^-1 u_c (eq. 51-52), with
   K of eq. 7 mapping the two foot wrenches to the CoM wrench;
4. per-foot force control: an admittance that shifts each foot's pose reference relative
   to the trunk until the measured foot wrench equals the distributed one, over a
   workspace position controller (one Newton step of the leg's inverse kinematics);
5. joint torques: contact-consistent gravity compensation with the desired foot wrenches
   (tau = g(q) - J^T u) plus a joint PD to the home posture shifted by step 4.

The paper's real robot used an H-infinity joint position servo under a Newton-method
workspace controller; step 5 is our stand-in for that servo (see
``docs/controllers/biped_force_distribution.md``).

Frames: world z up, the robot faces +x. The *support frame* has its origin at the
midpoint of the two sole centres and world-aligned axes; ZMP and CoM of the posture
controller are expressed in it (paper: "with respect to the origin").

Foot wrenches are always the wrench that the ground exerts on the foot, about the sole
centre, in world axes: u = [f_R, n_R, f_L, n_L] (12,), as in eq. 4-5.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import mujoco
import numpy as np

from optobal.controllers.orientation import body_angles_from_quat

GRAVITY_M_S2 = 9.81  # standard gravity [m/s^2]; the scene uses MuJoCo's default 9.81

# Table 1 of paper 004: the weights w1..w12 of W (eq. 52), in the order of u.
TABLE1_WEIGHTS: tuple[float, ...] = (
    1.0, 1.0, 1.0, 0.25, 0.25, 0.01,  # right foot: f_x, f_y, f_z, n_x, n_y, n_z
    1.0, 1.0, 1.0, 0.25, 0.25, 0.01,  # left foot
)  # fmt: skip
N_FOOT_WRENCH = 12  # two feet x (3 force + 3 moment)

# Model element names (scenes/biped_force_distribution/robot.xml); used only here.
TRUNK_BODY = "trunk"
HOME_KEY = "home"
FEET = ("right", "left")
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_JOINTS = ("right_shoulder_pitch", "left_shoulder_pitch")
IMU_QUAT_SENSOR = "imu_quat"
IMU_GYRO_SENSOR = "imu_gyro"

# Floor of the CoM height fed to the posture law [m]: keeps step() finite while a fallen
# robot lies on the floor (the runner, not the controller, declares the fall).
MIN_CONTROL_COM_HEIGHT_M = 0.05


def _sole_site(side: str) -> str:
    return f"{side}_sole"


def _ankle_site(side: str) -> str:
    return f"{side}_ankle_ft"


def _foot_body(side: str) -> str:
    return f"{side}_foot"


# --------------------------------------------------------------------------------------
# Parameters


def _check_positive(name: str, value: float) -> None:
    if not np.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")


def _check_nonnegative(name: str, value: float) -> None:
    if not np.isfinite(value) or value < 0.0:
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")


def validate_weights(weights: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """Check the 12 weights w1..w12 of W (eq. 52) and return them as an array.

    Raises:
        ValueError: wrong count, or a weight that is not finite and > 0 (named ``w<i>``).
    """
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.shape != (N_FOOT_WRENCH,):
        raise ValueError(f"weights must hold {N_FOOT_WRENCH} values w1..w12, got {w.size}")
    for i, value in enumerate(w, start=1):
        if not np.isfinite(value) or value <= 0.0:
            raise ValueError(f"weight w{i} must be finite and > 0, got {value!r}")
    return w


@dataclasses.dataclass(frozen=True)
class ForceDistributionParams:
    """Posture controller parameters, Table 1 of paper 004 (defaults as printed).

    Gains follow eq. 38-43: K_i1 multiplies a position/angle error, K_i2 a velocity.
    """

    mass_kg: float = 21.446  # m
    inertia_x_kg_m2: float = 1.0  # J_x, body roll inertia of the reduced model
    inertia_y_kg_m2: float = 1.5  # J_y, pitch
    inertia_z_kg_m2: float = 1.5  # J_z, yaw
    k11: float = 1.0  # CoM x  [1/s^2]
    k12: float = 2.0  # CoM x  [1/s]
    k21: float = 4.0  # CoM y  [1/s^2]
    k22: float = 4.0  # CoM y  [1/s]
    k31: float = 100.0  # CoM z [1/s^2]
    k32: float = 20.0  # CoM z [1/s]
    k41: float = 100.0  # roll  [1/s^2]
    k42: float = 20.0  # roll  [1/s]
    k51: float = 10.0  # pitch [1/s^2]
    k52: float = 20.0  # pitch [1/s]
    k61: float = 25.0  # yaw   [1/s^2]
    k62: float = 10.0  # yaw   [1/s]
    zmp_x_limits_m: tuple[float, float] = (-0.071, 0.071)  # (ZMP_lx, ZMP_ux), eq. 44
    zmp_y_limits_m: tuple[float, float] = (-0.148, 0.148)  # (ZMP_ly, ZMP_uy), eq. 45
    weights: tuple[float, ...] = TABLE1_WEIGHTS  # w1..w12, eq. 52
    gravity_m_s2: float = GRAVITY_M_S2
    # Not in the paper: floor of the commanded f_Cz as a fraction of m g. The ground can
    # only push, and eq. 38-39 divide by f_Cz; 0.05 keeps the ZMP lever bounded in a bounce.
    f_cz_min_fraction: float = 0.05

    def __post_init__(self) -> None:
        _check_positive("mass_kg", self.mass_kg)
        if not (np.isfinite(self.f_cz_min_fraction) and 0.0 < self.f_cz_min_fraction <= 1.0):
            raise ValueError(f"f_cz_min_fraction must be in (0, 1], got {self.f_cz_min_fraction!r}")
        _check_positive("inertia_x_kg_m2", self.inertia_x_kg_m2)
        _check_positive("inertia_y_kg_m2", self.inertia_y_kg_m2)
        _check_positive("inertia_z_kg_m2", self.inertia_z_kg_m2)
        _check_positive("gravity_m_s2", self.gravity_m_s2)
        for name in ("k11", "k12", "k21", "k22", "k31", "k32",
                     "k41", "k42", "k51", "k52", "k61", "k62"):  # fmt: skip
            _check_nonnegative(name, getattr(self, name))
        for name in ("zmp_x_limits_m", "zmp_y_limits_m"):
            lo, hi = getattr(self, name)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(
                    f"{name} must be finite (lower, upper) with lower < upper, got {(lo, hi)!r}"
                )
        validate_weights(self.weights)


@dataclasses.dataclass(frozen=True)
class ServoGains:
    """Gains of the force-control and joint-servo layers (ours, not in the paper).

    The admittance compliances are chosen so that the force loop is ~10x slower than the
    joint servo: with a foot-space stiffness of the PD-held leg of order 1e3-1e4 N/m the
    force error decays at C k ~ 2-20 1/s.
    """

    leg_kp_n_m_per_rad: float = 400.0  # joint PD stiffness, legs
    leg_kd_n_m_s_per_rad: float = 8.0  # k_D dt / (armature 0.02) = 0.4 < 1: stable at 1 kHz
    arm_kp_n_m_per_rad: float = 20.0
    arm_kd_n_m_s_per_rad: float = 1.0
    force_compliance_m_per_n_s: float = 0.002  # foot position rate per N of force error
    moment_compliance_rad_per_n_m_s: float = 0.02  # foot angle rate per N m of moment error
    admittance_leak_1_s: float = 0.5  # pulls the offsets back to the home posture [1/s]
    max_position_offset_m: float = 0.03  # |foot position offset| per axis
    max_angle_offset_rad: float = 0.15  # |foot angle offset| per axis

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            name = field.name
            value = getattr(self, name)
            if name.startswith("max_"):
                _check_positive(name, value)
            else:
                _check_nonnegative(name, value)


# --------------------------------------------------------------------------------------
# Pure functions, one per equation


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


# --------------------------------------------------------------------------------------
# The controller


class ForceDistributionTelemetry(NamedTuple):
    """What paper 004 plots (Fig. 5-7), plus the intermediate wrenches."""

    time_s: float
    com_m: np.ndarray  # (3,) CoM in the world
    com_error_m: np.ndarray  # (3,) CoM minus its reference (Fig. 5a)
    body_angles_rad: np.ndarray  # (3,) trunk roll, pitch, yaw
    body_angle_error_rad: np.ndarray  # (3,) minus their references (Fig. 5b)
    com_support_m: np.ndarray  # (3,) CoM in the support frame (Fig. 6-7 "COM")
    zmp_command_m: np.ndarray  # (2,) clipped ZMP command, support frame (eq. 44-45)
    zmp_measured_m: np.ndarray  # (2,) ZMP from the ankle F/T sensors, support frame (Fig. 6)
    com_wrench: np.ndarray  # (6,) u_c
    foot_wrench_desired: np.ndarray  # (12,) u of eq. 51
    foot_wrench_measured: np.ndarray  # (12,) from the sensors


class BiPedForceDistributionController:
    """Posture control with optimal force distribution (paper 004, Fig. 4 simplified).

    Usage: ``reset(model, data)`` once, then every physics step, with the data's position-
    and velocity-dependent quantities current (after ``mj_forward`` or ``mj_step1``),
    ``data.ctrl[:] = step(model, data)``. The F/T sensors are read as last computed (one
    physics step old after ``mj_step1``), like a sampled sensor.
    """

    def __init__(
        self, params: ForceDistributionParams | None = None, gains: ServoGains | None = None
    ) -> None:
        self.params = params if params is not None else ForceDistributionParams()
        self.gains = gains if gains is not None else ServoGains()
        self.telemetry: ForceDistributionTelemetry | None = None
        self._ready = False

    # ---- setup ---------------------------------------------------------------------

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Resolve names, read the home posture and the posture references, zero the state.

        The references (CoM in the support frame, body angles) are those of the model's
        ``home`` keyframe. ``data`` is only read.

        Raises:
            ValueError: the model lacks the home keyframe or a named element.
        """
        del data  # the references come from the keyframe, not the current state
        try:
            key = model.key(HOME_KEY)
        except KeyError as err:
            raise ValueError(f"model has no keyframe named {HOME_KEY!r}") from err
        g = self.gains
        self._trunk = model.body(TRUNK_BODY).id
        self._sole_sites = [model.site(_sole_site(s)).id for s in FEET]
        self._ankle_sites = [model.site(_ankle_site(s)).id for s in FEET]
        self._foot_bodies = [model.body(_foot_body(s)).id for s in FEET]
        self._foot_mass = [float(model.body_subtreemass[b]) for b in self._foot_bodies]
        self._force_adr = [self._sensor_adr(model, f"{s}_ankle_force") for s in FEET]
        self._torque_adr = [self._sensor_adr(model, f"{s}_ankle_torque") for s in FEET]
        self._quat_adr = self._sensor_adr(model, IMU_QUAT_SENSOR)
        self._gyro_adr = self._sensor_adr(model, IMU_GYRO_SENSOR)
        self._imu_site = int(model.sensor(IMU_GYRO_SENSOR).objid[0])

        # Joints of each leg (qpos and dof addresses) and of the arms.
        self._leg_qadr = [
            np.array([model.joint(f"{s}_{j}").qposadr[0] for j in LEG_JOINTS]) for s in FEET
        ]
        self._leg_dadr = [
            np.array([model.joint(f"{s}_{j}").dofadr[0] for j in LEG_JOINTS]) for s in FEET
        ]
        self._arm_qadr = np.array([model.joint(j).qposadr[0] for j in ARM_JOINTS])
        self._arm_dadr = np.array([model.joint(j).dofadr[0] for j in ARM_JOINTS])

        # Actuators by the joint they drive (actuators are named after their joints).
        joint_of_actuator = model.actuator_trnid[:, 0]
        self._act_dadr = np.array([model.jnt_dofadr[j] for j in joint_of_actuator])
        self._ctrl_lo = model.actuator_ctrlrange[:, 0].copy()
        self._ctrl_hi = model.actuator_ctrlrange[:, 1].copy()

        self._q_home = key.qpos.copy()
        scratch = mujoco.MjData(model)
        scratch.qpos[:] = key.qpos
        mujoco.mj_forward(model, scratch)
        self._com_ref = self._com(scratch) - self._support_origin(scratch)
        self._angles_ref = body_angles_from_quat(
            scratch.sensordata[self._quat_adr : self._quat_adr + 4]
        )
        self._offsets = [np.zeros(6) for _ in FEET]
        self._compliance = np.array(
            [g.force_compliance_m_per_n_s] * 3 + [g.moment_compliance_rad_per_n_m_s] * 3
        )
        self._offset_limit = np.array([g.max_position_offset_m] * 3 + [g.max_angle_offset_rad] * 3)
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self._jac_com = np.zeros((3, model.nv))
        self.telemetry = None
        self._ready = True

    @staticmethod
    def _sensor_adr(model: mujoco.MjModel, name: str) -> int:
        return int(model.sensor(name).adr[0])

    # ---- state readers (plain MuJoCo) ----------------------------------------------

    def _com(self, data: mujoco.MjData) -> np.ndarray:
        return data.subtree_com[self._trunk].copy()

    def _support_origin(self, data: mujoco.MjData) -> np.ndarray:
        return 0.5 * (data.site_xpos[self._sole_sites[0]] + data.site_xpos[self._sole_sites[1]])

    def _com_velocity(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        mujoco.mj_jacSubtreeCom(model, data, self._jac_com, self._trunk)
        return self._jac_com @ data.qvel

    def _foot_jacobian(self, model: mujoco.MjModel, data: mujoco.MjData, foot: int) -> np.ndarray:
        mujoco.mj_jacSite(model, data, self._jacp, self._jacr, self._sole_sites[foot])
        return np.vstack([self._jacp, self._jacr])  # (6, nv)

    def _measured_foot_wrench(self, data: mujoco.MjData, foot: int) -> np.ndarray:
        fa, ta = self._force_adr[foot], self._torque_adr[foot]
        site = self._ankle_sites[foot]
        return ground_wrench_from_ankle_sensor(
            data.sensordata[fa : fa + 3],
            data.sensordata[ta : ta + 3],
            data.site_xmat[site].reshape(3, 3),
            data.site_xpos[site],
            data.site_xpos[self._sole_sites[foot]],
            self._foot_mass[foot],
            data.xipos[self._foot_bodies[foot]],
            self.params.gravity_m_s2,
        )

    # ---- control ---------------------------------------------------------------------

    def step(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """One control period: returns the actuator torques (nu,) [N m], within ctrlrange.

        Also sets ``self.telemetry``. Raises ValueError if called before ``reset``.
        """
        if not self._ready:
            raise ValueError("call reset(model, data) before step(model, data)")
        p, g = self.params, self.gains
        dt = float(model.opt.timestep)

        # State.
        origin = self._support_origin(data)
        com_world = self._com(data)
        com = com_world - origin  # support frame (3,)
        com_vel = self._com_velocity(model, data)
        angles = body_angles_from_quat(data.sensordata[self._quat_adr : self._quat_adr + 4])
        gyro_local = data.sensordata[self._gyro_adr : self._gyro_adr + 3]
        body_rate = data.site_xmat[self._imu_site].reshape(3, 3) @ gyro_local  # world axes
        soles = [data.site_xpos[s] for s in self._sole_sites]

        # 1-3: posture control -> CoM wrench -> distribution.
        com_law = np.array([com[0], com[1], max(com[2], MIN_CONTROL_COM_HEIGHT_M)])
        command = posture_control(
            com_law, self._com_ref, com_vel, angles, self._angles_ref, body_rate, p
        )
        u_c = com_wrench(com_law, command)
        k = foot_to_com_matrix(soles[0] - com_world, soles[1] - com_world)
        u_des = distribute_wrench(k, u_c, p.weights)  # (12,)
        u_meas = np.concatenate([self._measured_foot_wrench(data, i) for i in range(2)])

        # 4-5: per-foot admittance over the leg's workspace position control, then torques.
        tau = data.qfrc_bias.copy()  # (nv,) gravity + Coriolis at the current state
        q_ref = self._q_home.copy()
        for i in range(2):
            sl = slice(6 * i, 6 * i + 6)
            self._offsets[i] = admittance_step(
                self._offsets[i],
                u_meas[sl],
                u_des[sl],
                self._compliance,
                g.admittance_leak_1_s,
                dt,
                self._offset_limit,
            )
            jac = self._foot_jacobian(model, data, i)  # (6, nv)
            tau -= jac.T @ u_des[sl]  # contact-consistent gravity compensation + force
            leg_jac = jac[:, self._leg_dadr[i]]  # (6, 6): foot twist per leg joint rate
            q_ref[self._leg_qadr[i]] += np.linalg.lstsq(leg_jac, self._offsets[i], rcond=1e-6)[0]
        for qadr, dadr in zip(self._leg_qadr, self._leg_dadr, strict=True):
            tau[dadr] += (
                g.leg_kp_n_m_per_rad * (q_ref[qadr] - data.qpos[qadr])
                - g.leg_kd_n_m_s_per_rad * data.qvel[dadr]
            )
        tau[self._arm_dadr] += (
            g.arm_kp_n_m_per_rad * (q_ref[self._arm_qadr] - data.qpos[self._arm_qadr])
            - g.arm_kd_n_m_s_per_rad * data.qvel[self._arm_dadr]
        )
        ctrl = np.clip(tau[self._act_dadr], self._ctrl_lo, self._ctrl_hi)

        f0, n0 = foot_wrenches_at_origin(soles[0] - origin, soles[1] - origin, u_meas)
        zmp_measured = (
            zmp_from_wrench(f0, n0) if f0[2] > 0.0 else np.full(2, np.nan)
        )  # airborne: no ZMP
        self.telemetry = ForceDistributionTelemetry(
            time_s=float(data.time),
            com_m=com_world,
            com_error_m=com - self._com_ref,
            body_angles_rad=angles,
            body_angle_error_rad=angles - self._angles_ref,
            com_support_m=com,
            zmp_command_m=command.zmp_m,
            zmp_measured_m=zmp_measured,
            com_wrench=u_c,
            foot_wrench_desired=u_des,
            foot_wrench_measured=u_meas,
        )
        return ctrl
