"""Leg kinematics of the paper-000 quadruped (eq. 7-8): ^B P_foot = W(theta_0..2).

Each leg: hip roll (about x) at the hip offset, L0 sideways to the hip pitch axis (about
y), L1 down to the knee (pitch, about y), L2 down to the foot-sphere centre. Zero angles:
leg straight down. Positive pitch swings the link backward (a rotation about +y takes
-z towards -x); the knee bends backward (theta_2 < 0), the elbow-back posture of the
Spotmini model. Positions are in the trunk frame (origin at the trunk CoM) [m].

The paper writes W as a product of four Denavit-Hartenberg transforms (eq. 7-8); the
closed form below is that product multiplied out for this joint layout.
"""

from __future__ import annotations

import numpy as np

from optobal.runs.units import GRAVITY_M_S2

from .params import LEG_END, LEG_SIDE, RobotGeometry


def hip_position(leg: int, geometry: RobotGeometry) -> np.ndarray:
    """Hip roll axis of ``leg`` in the trunk frame (3,) [m] (Table I hip offsets)."""
    g = geometry
    return np.array([LEG_END[leg] * g.hip_x_m, LEG_SIDE[leg] * g.hip_y_m, -g.hip_z_m])


def _sagittal(theta: np.ndarray, leg: int, g: RobotGeometry) -> np.ndarray:
    """u: the foot relative to the hip roll axis before the roll rotation (3,)."""
    _, t1, t2 = theta
    return np.array(
        [
            -g.l1_m * np.sin(t1) - g.l2_m * np.sin(t1 + t2),
            LEG_SIDE[leg] * g.l0_m,
            -g.l1_m * np.cos(t1) - g.l2_m * np.cos(t1 + t2),
        ]
    )


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def foot_position(theta: np.ndarray, leg: int, geometry: RobotGeometry) -> np.ndarray:
    """W(theta_0, theta_1, theta_2) of eq. 8: foot-sphere centre in the trunk frame (3,) [m].

    Args:
        theta: hip roll, hip pitch, knee angles (3,) [rad].
        leg: 0..3 (paper legs 1..4).
    """
    theta = np.asarray(theta, dtype=float)
    return hip_position(leg, geometry) + _rot_x(theta[0]) @ _sagittal(theta, leg, geometry)


def foot_jacobian(theta: np.ndarray, leg: int, geometry: RobotGeometry) -> np.ndarray:
    """^B J_i of eq. 12 and 29: d(foot position) / d(theta) in the trunk frame (3, 3) [m/rad]."""
    return _chain_point_jacobian(theta, leg, geometry, geometry.l1_m, geometry.l2_m)


def _chain_point_jacobian(
    theta: np.ndarray, leg: int, g: RobotGeometry, a: float, b: float
) -> np.ndarray:
    """Trunk-frame Jacobian (3, 3) of the point u = (-a s1 - b s12, side L0, -a c1 - b c12)
    rolled by theta_0: a along the upper leg, then b along the lower leg."""
    t0, t1, t2 = np.asarray(theta, dtype=float)
    u = np.array(
        [-a * np.sin(t1) - b * np.sin(t1 + t2), LEG_SIDE[leg] * g.l0_m,
         -a * np.cos(t1) - b * np.cos(t1 + t2)]
    )  # fmt: skip
    rx = _rot_x(t0)
    c0, s0 = np.cos(t0), np.sin(t0)
    d0 = np.array([0.0, -s0 * u[1] - c0 * u[2], c0 * u[1] - s0 * u[2]])
    du1 = np.array(
        [-a * np.cos(t1) - b * np.cos(t1 + t2), 0.0, a * np.sin(t1) + b * np.sin(t1 + t2)]
    )
    du2 = np.array([-b * np.cos(t1 + t2), 0.0, b * np.sin(t1 + t2)])
    return np.column_stack([d0, rx @ du1, rx @ du2])


def leg_gravity_torques(
    theta: np.ndarray,
    leg: int,
    geometry: RobotGeometry,
    rotation: np.ndarray,
    gravity_m_s2: float = GRAVITY_M_S2,
) -> np.ndarray:
    """Joint torques that hold the leg's own links against gravity (3,) [N m].

    tau_g = sum_k J_k^T (m_k g e_z) over the upper and lower leg, their CoMs at the
    middle of L1 and L2 (robot.xml). The hip link (its CoM on the roll axis line,
    L0 / 2 sideways) loads only the roll joint, through its lateral offset.

    Args:
        theta: joint angles (3,) [rad]; leg: 0..3; geometry: Table I;
        rotation: trunk orientation, body to world (3, 3).
    """
    g = geometry
    r = np.asarray(rotation, dtype=float)
    weight = np.array([0.0, 0.0, gravity_m_s2])
    tau = np.zeros(3)
    for mass, a, b in (
        (g.upper_leg_mass_kg, 0.5 * g.l1_m, 0.0),
        (g.lower_leg_mass_kg, g.l1_m, 0.5 * g.l2_m),
    ):
        tau += (r @ _chain_point_jacobian(theta, leg, g, a, b)).T @ (mass * weight)
    # Hip link: CoM at L0 / 2 sideways from the roll axis; moment arm about x only.
    t0 = float(np.asarray(theta, dtype=float)[0])
    hip_com = _rot_x(t0) @ np.array([0.0, 0.5 * LEG_SIDE[leg] * g.l0_m, 0.0])
    hip_jac_x = r @ np.cross(np.array([1.0, 0.0, 0.0]), hip_com)  # d(CoM)/d(theta_0), world
    tau[0] += float(hip_jac_x @ (g.hip_mass_kg * weight))
    return tau


def lower_leg_angular_jacobian(theta: np.ndarray) -> np.ndarray:
    """d(angular velocity of the lower leg) / d(theta) in the trunk frame (3, 3) [1].

    Hip roll turns about the trunk's x axis; hip pitch and knee about the roll-rotated
    y axis, R_x(theta_0) e_y.
    """
    axis_pitch = _rot_x(float(np.asarray(theta, dtype=float)[0])) @ np.array([0.0, 1.0, 0.0])
    return np.column_stack([np.array([1.0, 0.0, 0.0]), axis_pitch, axis_pitch])


def contact_jacobian(
    theta: np.ndarray, leg: int, geometry: RobotGeometry, rotation: np.ndarray
) -> np.ndarray:
    """Eq. 12's ^B J_i for the point where the foot touches the ground, world axes (3, 3).

    A ground force acts at the contact point, one foot radius r below the sphere centre
    c, not at c. The material point of the lower leg there moves at
    v_p = v_c + w x rho with rho = (0, 0, -r) (world), so J_p = J_c - [rho]x J_w. Mapping
    a stance force with J_c instead leaves out the moment r F_x about the sphere centre
    in both pitch joints: the leg then delivers a foot force that differs from the
    commanded one by ~r / L2 F_x (10 % of the passive x force for this robot), and the
    moment that difference makes about the CoM (its lever is the CoM height) is the
    pitch disturbance of every stance.

    Args:
        theta: hip roll, hip pitch, knee angles (3,) [rad].
        leg: 0..3.
        geometry: Table I.
        rotation: trunk orientation, body to world (3, 3).
    """
    r = np.asarray(rotation, dtype=float)
    rho = np.array([0.0, 0.0, -geometry.foot_radius_m])
    skew_rho = np.array([[0.0, -rho[2], rho[1]], [rho[2], 0.0, -rho[0]], [-rho[1], rho[0], 0.0]])
    return r @ foot_jacobian(theta, leg, geometry) - skew_rho @ (
        r @ lower_leg_angular_jacobian(theta)
    )


def leg_inverse_kinematics(foot_m: np.ndarray, leg: int, geometry: RobotGeometry) -> np.ndarray:
    """Joint angles that put the foot-sphere centre at ``foot_m`` (trunk frame) [rad].

    The solution with the leg below its hip and the knee bent backward (theta_2 <= 0).

    Raises:
        ValueError: the point is out of the leg's reach.
    """
    g = geometry
    r = np.asarray(foot_m, dtype=float) - hip_position(leg, g)
    side_l0 = LEG_SIDE[leg] * g.l0_m
    yz_sq = r[1] ** 2 + r[2] ** 2 - g.l0_m**2
    if yz_sq <= 0.0:
        raise ValueError(f"foot_m={foot_m!r} is inside the hip offset L0 of leg {leg}")
    uz = -np.sqrt(yz_sq)
    t0 = np.arctan2(r[2], r[1]) - np.arctan2(uz, side_l0)
    t0 = (t0 + np.pi) % (2.0 * np.pi) - np.pi
    ux = r[0]
    cos_knee = (ux**2 + uz**2 - g.l1_m**2 - g.l2_m**2) / (2.0 * g.l1_m * g.l2_m)
    if not -1.0 <= cos_knee <= 1.0:
        raise ValueError(
            f"foot_m={foot_m!r} is out of reach of leg {leg} "
            f"(|hip pitch to foot| must be in [{abs(g.l1_m - g.l2_m):.4f}, "
            f"{g.l1_m + g.l2_m:.4f}] m)"
        )
    t2 = -np.arccos(cos_knee)
    alpha = np.arctan2(-ux, -uz)
    t1 = alpha - np.arctan2(g.l2_m * np.sin(t2), g.l1_m + g.l2_m * np.cos(t2))
    return np.array([t0, t1, t2])
