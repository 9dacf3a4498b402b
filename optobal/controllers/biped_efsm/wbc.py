"""Operational-space whole-body control of paper 001 (section IV, appendices A-D), Pinocchio.

Dynamics (section IV-A), with lambda the ground reaction on the robot:
    A q'' + b + g = S^T Gamma + J_c^T lambda,   J_c q'' + J_c' q' = 0.
The paper writes "+ J_c^T f_c" on the left, so its f_c = -lambda; the CoPs of eq. 18, 22
are ratios and do not change with that sign. Shapes: n = 18 (free flyer + 12 joints),
k = 12 actuated joints, c = 6 (single support) or 12 (double support), m task rows.

Readings (each pinned by a test):
- P = A^-1 N_c^T = A^-1 - A^-1 J_c^T Lambda_c J_c A^-1 (n, n), the contact-consistent
  inverse inertia; W = S P S^T (k, k) of appendix A.
- Tilde-J^T (appendix A, "(J-bar^T S^T)^+W"): with Phi = J P S^T (m, k),
  Tilde-J^T Lambda = W^+ Phi^T (Phi W^+ Phi^T)^-1 =: T, so Gamma = T x''* gives x'' = x''*
  when the bias is compensated. Tilde-N^T = I - T Phi (k, k).
- Eq. 11's Tilde-N_1^T Tilde-N_2^T is the projector onto the null space of tasks 1 and 2
  together; we form it from the stacked [Phi_1; Phi_2] (the same projector as the
  product with task 2 restricted to task 1's null space).
- Gamma_gc (appendix B, whose printed signs were lost): the torque that makes the joint
  accelerations of the contact-constrained robot zero without task forces:
  W Gamma_gc = S (P (b + g) + A^-1 J_c^T Lambda_c J_c' q'); Gamma_gc = W^+ (...).
- What joint-space compensation leaves of mu + p (eq. 6, 12) is the task-space bias
  acceleration J' q' + J q''_0 (q''_0: the acceleration under Gamma_gc alone); we take it
  out of the reference: F = Lambda (x''* - J' q' - J q''_0).
- Y_c (appendix C) must contain the inverse of S_c J-bar_c^T S^T v_2 (a 6 x 6 matrix); the
  extraction lost the "^-1".
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from optobal.controllers.biped_efsm.state import BipedState
from optobal.errors import SceneError
from optobal.robots.biped_efsm import JOINTS, ROBOT_XML, SIDES, UPPER_BODY, sole_site

Array = NDArray[np.float64]
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


# --------------------------------------------------------------------------------------
# Pure algebra (numpy arrays in, arrays out)


def pinv_psd(w: Array, rank_tolerance: float) -> tuple[Array, Array]:
    """Pseudo-inverse of a symmetric PSD matrix and a basis of its null space.

    Eigen-decomposition W = V Sigma V^T (appendix C, eq. 14: U = V for symmetric W).
    Returns (W^+ (k, k), v_2 (k, k - rank)): eigenvalues below rank_tolerance x the largest
    count as zero.
    """
    sym = 0.5 * (w + w.T)
    vals, vecs = np.linalg.eigh(sym)
    keep = vals > rank_tolerance * max(vals[-1], 1e-300)
    v1 = vecs[:, keep]
    w_pinv = (v1 / vals[keep]) @ v1.T
    return w_pinv, vecs[:, ~keep]


class ContactDynamics(NamedTuple):
    """The contact-constrained quantities of section IV-A and appendix A."""

    a_inv: Array  # A^-1 (n, n)
    p: Array  # A^-1 N_c^T (n, n)
    lambda_c: Array  # Lambda_c (c, c)
    g_map: Array  # G = Lambda_c J_c A^-1 S^T (c, k): lambda = lambda_0 - G Gamma
    lambda_0: Array  # ground reaction with Gamma = 0 (c,)
    w: Array  # W = S P S^T (k, k)
    w_pinv: Array  # W^+ (k, k)
    v2: Array  # null-space basis of W (k, c - 6 in DS, k - 12 ... i.e. 6 or 0 columns)
    gamma_gc: Array  # Gamma_gc (k,), appendix B
    qdd_0: Array  # q'' under Gamma_gc alone (n,)


def contact_dynamics(
    a: Array, nle: Array, jc: Array, jc_dot_qd: Array, s: Array, rank_tolerance: float = 1e-9
) -> ContactDynamics:
    """Contact-constrained dynamics for inertia A (n, n), b + g (n,), contact Jacobian J_c
    (c, n) (c may be 0), J_c' q' (c,), selection S (k, n)."""
    a_inv = np.linalg.inv(a)
    a_inv = 0.5 * (a_inv + a_inv.T)
    if jc.shape[0]:
        ajt = a_inv @ jc.T  # (n, c)
        lambda_c = np.linalg.inv(jc @ ajt)  # (c, c)
        p = a_inv - ajt @ lambda_c @ ajt.T
        g_map = lambda_c @ ajt.T @ s.T  # (c, k)
        lambda_0 = lambda_c @ (ajt.T @ nle - jc_dot_qd)
        qdd_c = -ajt @ (lambda_c @ jc_dot_qd)  # (n,)
    else:
        lambda_c = np.zeros((0, 0))
        p = a_inv
        g_map = np.zeros((0, s.shape[0]))
        lambda_0 = np.zeros(0)
        qdd_c = np.zeros(a.shape[0])
    w = s @ p @ s.T
    w_pinv, v2 = pinv_psd(w, rank_tolerance)
    gamma_gc = w_pinv @ (s @ (p @ nle) - s @ qdd_c)
    qdd_0 = p @ (s.T @ gamma_gc - nle) + qdd_c
    return ContactDynamics(a_inv, p, lambda_c, g_map, lambda_0, w, w_pinv, v2, gamma_gc, qdd_0)


class TaskMaps(NamedTuple):
    """Appendix A for one (possibly stacked) task Jacobian J (m, n)."""

    phi: Array  # Phi = J P S^T (m, k): task acceleration per joint torque
    lam: Array  # Lambda = (J P J^T)^-1 (m, m), eq. 12
    t: Array  # T = W^+ Phi^T (Phi W^+ Phi^T)^-1 (k, m) = Tilde-J^T Lambda
    jt_tilde_t: Array  # Tilde-J^T = T Lambda^-1 (k, m)
    n_tilde_t: Array  # Tilde-N^T = I - T Phi (k, k)


def task_maps(j: Array, cd: ContactDynamics, s: Array) -> TaskMaps:
    jp = j @ cd.p  # (m, n)
    phi = jp @ s.T  # (m, k)
    lam_inv = jp @ j.T  # J P J^T = Lambda^-1 (eq. 12)
    wp = cd.w_pinv @ phi.T  # (k, m)
    t = wp @ np.linalg.inv(phi @ wp)
    return TaskMaps(phi, np.linalg.inv(lam_inv), t, t @ lam_inv, np.eye(s.shape[0]) - t @ phi)


def cross3(a: Array, b: Array) -> Array:
    """a x b for 3-vectors (np.cross costs ~15 us a call, most of it argument handling)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def skew(v: Array) -> Array:
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def grasp_map(contact_points: list[Array], origin: Array, rotation: Array) -> Array:
    """K of eq. 10: stacked contact wrenches [f; n about the contact point] (world axes)
    -> the resultant [F; M about `origin`] in the axes of `rotation` (3, 3; columns = the
    frame's axes in the world). Returns (6, 6 * len(contact_points))."""
    rt = rotation.T
    blocks = []
    for p in contact_points:
        blk = np.zeros((6, 6))
        blk[:3, :3] = rt
        blk[3:, :3] = rt @ skew(p - origin)
        blk[3:, 3:] = rt
        blocks.append(blk)
    return np.hstack(blocks)


def cop_from_wrench(wrench: Array) -> tuple[float, float]:
    """Eq. 18 and 22: x_p = -M_y / F_z, y_p = M_x / F_z (moments about a ground point)."""
    fz = wrench[2]
    return -wrench[4] / fz, wrench[3] / fz


def com_x_force(x_p_des: float, wrench_rest: Array, wrench_bias: Array, q1: float) -> float:
    """Appendix D-1: the CoM x force that places the LIPM part of the CoP at x_p^des.

    ^xF_m = -((^zF_c|2 + ^zF_c|3 + ^zF_c|b) x_p^des + ^yM_c|b) / Q_1, with Q_1 = dM_y/dF_m
    (eq. 21); wrench_rest = F_c|2 + F_c|3 (its moments are excluded, eq. 20).
    """
    fz = wrench_rest[2] + wrench_bias[2]
    return -(fz * x_p_des + wrench_bias[4]) / q1


def balancing_force(
    q3: Array, f3: Array, cop_target: tuple[float, float], wrench_sigma: Array
) -> Array:
    """F_3^bal of eq. 29: the upper-body task force change that moves the expected CoP to
    cop_target = (x_p', y_p'), assuming ^zF'_c|3 ~ 0 (eq. 26-28). Returns (2,)."""
    xp, yp = cop_target
    fz = wrench_sigma[2]
    moments = np.array([yp * fz - wrench_sigma[3], -xp * fz - wrench_sigma[4]])  # eq. 26-27
    return np.linalg.solve(q3, moments) - f3


def redistribution_torque(v2: Array, g_map: Array, select: Array, f_cor: Array) -> Array:
    """Gamma_c = Y_c f_c^cor (appendix C, eq. 15-16) with Y_c = v_2 (S_c dlambda/dalpha)^-1.

    Torques in span(v_2) (the null space of W) change no acceleration, only the internal
    wrench between the feet; S_c (6, c) selects the wrench of one foot. Returns (k,).
    """
    m = -select @ g_map @ v2  # dlambda_selected / dalpha (6, 6)
    return v2 @ np.linalg.solve(m, f_cor)


def min_tangential_distribution(
    wrenches: Array,
    k_world: Array,
    normal_weight: float,
    contact_length_m: float,
    per_normal_force: bool = True,
) -> Array:
    """The foot wrenches of least tangential force and moment that keep the resultant
    k_world @ wrenches (the objective of [35] used for f_c^cor, appendix C). (c,) -> (c,).

    per_normal_force False: the paper's objective, one weighted least-norm pass with the
    same weights for both feet. Its unloading foot keeps a share of the tangential force
    and yaw moment up to the contact switch; epsilon (section IV-B) is what drives that
    foot's target wrench to zero. per_normal_force True (ours, STAND): a second pass weighs
    each foot's tangential force and moment per unit of its own normal force (friction
    and CoP use), so a lightly loaded foot is not asked for half the friction; it already
    unloads the foot as the CoP reaches the other one, leaving epsilon nothing to do.
    """
    c = wrenches.shape[0]
    n_feet = c // 6

    def solve(scale: Array) -> Array:
        diag = np.concatenate(
            [[sc, sc, normal_weight] + [sc / contact_length_m**2] * 3 for sc in scale]
        )
        kd = k_world / diag
        return kd.T @ np.linalg.solve(kd @ k_world.T, k_world @ wrenches)

    first = solve(np.ones(n_feet))
    if not per_normal_force:
        return first
    fz = np.array([first[6 * i + 2] for i in range(n_feet)])
    total = max(float(fz.sum()), 1e-6)
    share = np.clip(fz / total, 0.02, 1.0)
    return solve(1.0 / share**2)


def orientation_error(r_des: Array, r: Array) -> Array:
    """Rotation vector of R_des R^T (world axes) [rad]: the angular error to close."""
    return pin.log3(r_des @ r.T)


def rot_z(yaw: float) -> Array:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# --------------------------------------------------------------------------------------
# Pinocchio model of robot.xml, joints mapped by name


class Kinematics(NamedTuple):
    """One Pinocchio evaluation at (q, v); world frame, LOCAL_WORLD_ALIGNED Jacobians."""

    a: Array  # A (n, n), armature included
    nle: Array  # b + g (n,)
    com: Array  # (3,)
    com_vel: Array  # (3,)
    j_com: Array  # (3, n)
    com_bias: Array  # J_com' q' (3,)
    sole_pos: dict[str, Array]  # (3,)
    sole_rot: dict[str, Array]  # (3, 3)
    j_sole: dict[str, Array]  # (6, n) [linear; angular]
    sole_bias: dict[str, Array]  # J' q' (6,) classical
    sole_vel: dict[str, Array]  # (6,) [linear; angular]
    ub_rot: Array  # upper body orientation (3, 3)
    ub_omega: Array  # upper body angular velocity, world (3,)
    j_ub: Array  # (3, n) angular rows
    ub_bias: Array  # (3,)


@dataclasses.dataclass
class RobotDynamics:
    """Pinocchio model built from robot.xml alone; the state's joints mapped to it by name."""

    robot_xml: Path = ROBOT_XML

    def __post_init__(self) -> None:
        path = Path(self.robot_xml)
        if not path.is_file():
            raise SceneError(f"robot file {path} does not exist")
        self.model = pin.buildModelFromMJCF(str(path))
        self.data = self.model.createData()
        self.nv = self.model.nv
        missing = [n for n in JOINTS if not self.model.existJointName(n)]
        if missing:
            raise SceneError(f"robot file {path} lacks joints {missing}")
        jts = [self.model.joints[self.model.getJointId(n)] for n in JOINTS]
        self.q_index = np.array([j.idx_q for j in jts])
        self.v_index = np.array([j.idx_v for j in jts])
        self.k = len(JOINTS)
        self.s = np.zeros((self.k, self.nv))  # selection of the actuated joints (k, n)
        self.s[np.arange(self.k), self.v_index] = 1.0
        self.sole_frame = {side: self.model.getFrameId(sole_site(side)) for side in SIDES}
        self.ub_frame = self.model.getFrameId(UPPER_BODY, pin.FrameType.BODY)
        self.mass = float(sum(i.mass for i in self.model.inertias))
        self._a0 = np.zeros(self.nv)

    def configuration(self, state: BipedState) -> tuple[Array, Array]:
        """Pinocchio (q, v) of a state. The state's base velocity is [world linear, base
        angular] (MuJoCo's free joint); Pinocchio's is [base linear, base angular]."""
        q = np.zeros(self.model.nq)
        v = np.zeros(self.nv)
        q[:3] = state.base_position
        w, x, y, z = state.base_quaternion
        q[3:7] = (x, y, z, w)
        q[self.q_index] = state.joint_position
        rot = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
        v[:3] = rot.T @ state.base_linear_velocity
        v[3:6] = state.base_angular_velocity
        v[self.v_index] = state.joint_velocity
        return q, v

    def evaluate(self, q: Array, v: Array) -> Kinematics:
        m, d = self.model, self.data
        j_com = pin.jacobianCenterOfMass(m, d, q).copy()
        pin.forwardKinematics(m, d, q, v, self._a0)
        pin.centerOfMass(m, d, q, v, self._a0)
        com, com_vel, com_bias = d.com[0].copy(), d.vcom[0].copy(), d.acom[0].copy()
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        a = pin.crba(m, d, q)
        a = np.triu(a) + np.triu(a, 1).T
        nle = pin.nonLinearEffects(m, d, q, v).copy()
        sole_pos, sole_rot, j_sole, sole_bias, sole_vel = {}, {}, {}, {}, {}
        for side, fid in self.sole_frame.items():
            sole_pos[side] = d.oMf[fid].translation.copy()
            sole_rot[side] = d.oMf[fid].rotation.copy()
            j_sole[side] = pin.getFrameJacobian(m, d, fid, LWA).copy()
            sole_bias[side] = pin.getFrameClassicalAcceleration(m, d, fid, LWA).vector.copy()
            sole_vel[side] = pin.getFrameVelocity(m, d, fid, LWA).vector.copy()
        fid = self.ub_frame
        ub_rot = d.oMf[fid].rotation.copy()
        j_ub = pin.getFrameJacobian(m, d, fid, LWA)[3:].copy()
        ub_omega = pin.getFrameVelocity(m, d, fid, LWA).angular.copy()
        ub_bias = pin.getFrameAcceleration(m, d, fid, LWA).angular.copy()
        return Kinematics(
            a, nle, com, com_vel, j_com, com_bias, sole_pos, sole_rot, j_sole, sole_bias,
            sole_vel, ub_rot, ub_omega, j_ub, ub_bias,
        )  # fmt: skip
