"""Leg kinematics of the paper-002 quadruped: hip roll -> hip pitch -> knee pitch.

Each leg hangs straight down (-z of the body) at zero angles. With q = (q1, q2, q3) =
(hip pitch, hip roll, knee), the actuator order, the foot centre relative to its hip,
in body axes, is

    p = R_x(q2) R_y(q1) [ (0, 0, -l1) + R_y(q3) (0, 0, -l2) ]

(l1 thigh, l2 shank; the hip body carries the roll hinge (x), the thigh the pitch
hinge (y), the shank the knee (y), as in robot.xml). The paper names the joints
("two hip joints about pitch and roll axes and a knee joint about pitch axis") but not
their order; its Fig. 5 is not in our text copy. Roll first is the order its Fig. 14
joint traces fit (leg 1 on the 10 deg slope: q11 in 0.05-0.35 rad, a small abduction;
q12 in 2.5-3.1 rad and q13 in -2.2..-1.0 rad, the sagittal hip and knee swinging
together) and the only order of these three hinges whose singularity (foot on the
roll axis) lies outside every stance. The knee bends with q3 < 0 (the knee sits
behind the hip-foot line, like the paper's negative q13 of Fig. 14).
"""

from __future__ import annotations

import numpy as np

from .params import RobotGeometry


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """R = R_z(yaw) R_y(pitch) R_x(roll), body to world."""
    r, p, y = rpy
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def matrix_to_quat(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (MuJoCo's order)."""
    m = np.asarray(rot, dtype=float)
    w = np.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2.0
    x = np.copysign(np.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2.0, m[2, 1] - m[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2.0, m[0, 2] - m[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2.0, m[1, 0] - m[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def leg_forward_kinematics(q: np.ndarray, geometry: RobotGeometry) -> np.ndarray:
    """Foot centre relative to the hip, in body axes [m] (3,), for joint angles
    q = (hip pitch, hip roll, knee) [rad] (the actuator order): roll first, then
    pitch, then knee, p = R_x(q2) R_y(q1) [(0, 0, -l1) + R_y(q3) (0, 0, -l2)]."""
    q1, q2, q3 = q
    l1, l2 = geometry.thigh_length_m, geometry.shank_length_m
    v = np.array([0.0, 0.0, -l1]) + rot_y(q3) @ np.array([0.0, 0.0, -l2])
    return rot_x(q2) @ rot_y(q1) @ v


def leg_reach_m(p_foot_in_hip_m: np.ndarray) -> tuple[float, float]:
    """(hip-foot distance, distance from the hip roll axis) [m] of a foot position in
    the hip frame: the two quantities the leg's workspace bounds (``leg_inverse_kinematics``)."""
    p = np.asarray(p_foot_in_hip_m, dtype=float)
    return float(np.linalg.norm(p)), float(np.hypot(p[1], p[2]))


def leg_inverse_kinematics(p_foot_in_hip_m: np.ndarray, geometry: RobotGeometry) -> np.ndarray:
    """Joint angles (q1 hip pitch, q2 hip roll, q3 knee) [rad] placing the foot centre
    at p (hip frame, body axes), on one branch everywhere: knee bent backwards
    (q3 <= 0), foot below the hip in the roll plane (|q2| < pi / 2).

    The roll-first chain (``leg_forward_kinematics``) is singular only where the foot
    lies on the roll axis (p_y = p_z = 0: a foot level with its hip), which no stance
    reaches; the pitch-first chain it replaced put the foot on the roll axis whenever
    the knee folded past acos(-l1 / l2) = 2.30 rad. Raises ValueError if p is out of
    reach (farther than l1 + l2, nearer than |l1 - l2|), or not below the hip.
    """
    p = np.asarray(p_foot_in_hip_m, dtype=float)
    l1, l2 = geometry.thigh_length_m, geometry.shank_length_m
    d2 = float(p @ p)
    c3 = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if not -1.0 <= c3 <= 1.0:
        raise ValueError(
            f"foot {np.round(p, 4)} m is out of reach: hip distance {np.sqrt(d2):.4f} m "
            f"outside [{abs(l1 - l2):.3f}, {l1 + l2:.3f}] m"
        )
    if p[2] >= 0.0:
        raise ValueError(f"foot {np.round(p, 4)} m is not below its hip (roll branch)")
    q3 = -float(np.arccos(c3))
    q2 = float(np.arctan2(p[1], -p[2]))
    r = float(np.hypot(p[1], p[2]))  # the foot's depth below the roll axis, in its plane
    ux, uz = -l2 * np.sin(q3), -l1 - l2 * np.cos(q3)
    q1 = float(np.arctan2(uz, ux) - np.arctan2(-r, p[0]))
    q1 = (q1 + np.pi) % (2.0 * np.pi) - np.pi
    return np.array([q1, q2, q3])


def feet_in_hip_frames(
    base_pos_m: np.ndarray,
    base_rot: np.ndarray,
    feet_world_m: np.ndarray,
    geometry: RobotGeometry,
) -> np.ndarray:
    """Foot centres (4, 3) in world -> relative to each hip, in body axes (4, 3)."""
    local = (np.asarray(feet_world_m) - np.asarray(base_pos_m)) @ np.asarray(base_rot)
    return local - geometry.hip_offsets_m()


def workspace_margin_m(feet_in_hips_m: np.ndarray, geometry: RobotGeometry) -> np.ndarray:
    """How far inside the leg's workspace each foot is [m], (...,) for feet (..., 3) in
    their hip frames: min(d - reach_min_m, reach_max_m - d), d the hip-foot distance
    (the knee's full fold and the planner's longest reach, ``RobotGeometry``); negative
    outside."""
    d = np.linalg.norm(np.asarray(feet_in_hips_m, dtype=float), axis=-1)
    return np.minimum(d - geometry.reach_min_m, geometry.reach_max_m - d)


def whole_body_ik(
    base_pos_m: np.ndarray,
    base_rot: np.ndarray,
    feet_world_m: np.ndarray,
    geometry: RobotGeometry,
) -> np.ndarray:
    """Joint angles (12,) [rad], legs in paper order, joints (hip pitch, hip roll,
    knee) per leg, for the base pose and world foot-centre positions (4, 3)."""
    rel = feet_in_hip_frames(base_pos_m, base_rot, feet_world_m, geometry)
    q = np.zeros(12)
    for leg in range(4):
        try:
            q[3 * leg : 3 * leg + 3] = leg_inverse_kinematics(rel[leg], geometry)
        except ValueError as exc:
            raise ValueError(f"leg {leg + 1}: {exc}") from None
    return q
