"""Pinocchio model of the COMAN-like robot, built from the robot file alone.

Pinocchio reads MJCF but not `<include>` and ignores tendons, so the model is built
from `robot.xml` and the SEA rotor hinges are locked out (`buildReducedModel`): their
bodies sit on the joint axes with negligible mass, so gravity, CoM and kinematics are
those of the link tree. Joints are mapped to MuJoCo by name, never by index.
Configuration order: Pinocchio's (free flyer [x y z qx qy qz qw], then joints).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from optobal.errors import SceneError
from optobal.robots import coman

#: Characteristic length [m] that weighs contact moments against forces when the weight
#: is shared between the feet (half the sole length): minimise |f|^2 + |n / l|^2.
CONTACT_MOMENT_LENGTH_M = 0.10


class RobotModel:
    """Gravity, CoM, frame kinematics and gravity derivatives of the link tree.

    A model is a function of its robot file alone: models of one file are equal and hash
    alike (the key of the quantities `optobal.model.reduction` caches per process)."""

    def __init__(self, robot_xml: Path = coman.ROBOT_XML) -> None:
        path = Path(robot_xml)
        if not path.is_file():
            raise SceneError(f"robot file {path} does not exist")
        try:
            full = pin.buildModelFromMJCF(str(path))
        except Exception as err:
            raise SceneError(f"Pinocchio cannot read robot file {path}: {err}") from err
        rotors = [full.getJointId(n) for n in full.names if n.endswith(coman.MOTOR_SUFFIX)]
        self.model = pin.buildReducedModel(full, rotors, pin.neutral(full))
        self.data = self.model.createData()
        self.nv = self.model.nv
        missing = [n for n in coman.LINK_JOINTS if not self.model.existJointName(n)]
        if missing:
            raise SceneError(f"robot file {path} lacks joints {missing}")
        joints = [self.model.joints[self.model.getJointId(n)] for n in coman.LINK_JOINTS]
        self.link_q_index = np.array([j.idx_q for j in joints])  # (25,)
        self.link_v_index = np.array([j.idx_v for j in joints])  # (25,)
        self.total_mass = float(sum(i.mass for i in self.model.inertias))
        self.robot_xml = path.resolve()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, RobotModel) and other.robot_xml == self.robot_xml

    def __hash__(self) -> int:
        return hash(self.robot_xml)

    # --- configurations ------------------------------------------------------------
    def configuration(
        self,
        base_position: NDArray[np.float64],
        base_quat_wxyz: NDArray[np.float64],
        q_links: NDArray[np.float64],
    ) -> NDArray[np.float64]:
        """Pinocchio q (nq,) from a base pose and the 25 link joints (LINK_JOINTS order)."""
        q = pin.neutral(self.model)
        q[:3] = base_position
        w, x, y, z = base_quat_wxyz
        q[3:7] = (x, y, z, w)
        q[self.link_q_index] = q_links
        return q

    # --- quantities ----------------------------------------------------------------
    def gravity(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Generalized gravity g(q) (nv,): the torques that hold the tree still [N m, N]."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def gravity_derivative(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """d g / d q (nv, nv) (paper 003 eq. 4: the Hessian of the potential energy)."""
        return pin.computeGeneralizedGravityDerivatives(self.model, self.data, q).copy()

    def com(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return pin.centerOfMass(self.model, self.data, q).copy()

    def frame_placement(self, q: NDArray[np.float64], frame: str) -> pin.SE3:
        fid = self.model.getFrameId(frame)
        pin.framesForwardKinematics(self.model, self.data, q)
        return pin.SE3(self.data.oMf[fid])

    def frame_jacobian(self, q: NDArray[np.float64], frame: str) -> NDArray[np.float64]:
        """(6, nv) Jacobian of `frame` [linear; angular], world-aligned axes at its origin."""
        fid = self.model.getFrameId(frame)
        return pin.computeFrameJacobian(
            self.model, self.data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        ).copy()

    def contact_jacobian(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """(12, nv) stacked 6D Jacobians of both soles (right, left)."""
        return np.vstack([self.frame_jacobian(q, coman.SOLE_SITE[s]) for s in coman.SIDES])

    def contact_consistent_gravity(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Link-joint torques (25,) that hold configuration q in double support [N m].

        With both soles fixed, g(q) = S^T tau + J_c^T lambda. The six floating-base rows
        fix the contact wrenches only up to the internal wrench between the feet; we take
        the lambda of least weighted norm (forces, moments / CONTACT_MOMENT_LENGTH_M) that
        satisfies them, then tau = g_joints - J_c,joints^T lambda.
        """
        g = self.gravity(q)  # (nv,)
        jc = self.contact_jacobian(q)  # (12, nv)
        jb = jc[:, :6]  # (12, 6)
        w_inv = np.diag(np.tile([1.0, 1.0, 1.0] + [CONTACT_MOMENT_LENGTH_M**2] * 3, 2))
        lam = w_inv @ jb @ np.linalg.solve(jb.T @ w_inv @ jb, g[:6])  # (12,)
        tau_all = g - jc.T @ lam
        return tau_all[self.link_v_index]
