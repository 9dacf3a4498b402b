"""The paper-002 controller: the trot plan's joint angles sent feed-forward to the
position servos ("the path data ... are sent to the motors with feed-forward
controller"), with two options of ours (servo sag compensation, body-height feedback).

It follows the controller protocol of `optobal.control.episode`: `reset` once on the
initial state, then `step` on a `TrotState` (typed, read-only, built by the runner)
returning the 12 joint targets; it never sees MuJoCo's data.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from optobal.robots.quadruped_zmp3d import JOINT_NAMES, ROOT_JOINT, foot_site_name

from .kinematics import whole_body_ik
from .scene import actuator_and_qpos_indices
from .trot import TrotPlan


@dataclass(frozen=True)
class TrotState:
    """What the controller reads of the robot at a control tick.

    time_s: simulated time [s]; base_position_m: (3,) the base body's world position
    [m] (read-only copy).
    """

    time_s: float
    base_position_m: np.ndarray

    def __post_init__(self) -> None:
        position = np.array(self.base_position_m, dtype=float)
        position.setflags(write=False)
        object.__setattr__(self, "base_position_m", position)


@dataclass(frozen=True)
class StartPose:
    """Where the world starts: base position (3,), rotation (3, 3), joint angles (12,)."""

    base_position_m: np.ndarray
    base_rotation: np.ndarray
    joint_angles_rad: np.ndarray


class SagCompensation:
    """Joint-target offsets that pre-deflect the position servos by the static load the
    plan puts on them (ours, not the paper's; still feed-forward).

    tau = g_legs(q) - J_foot(q)^T f, with q the *planned* configuration and f the
    planned foot forces (``TrotPlan.foot_forces_n``), is the torque that holds the
    legs' weight and the planned ground forces; a servo of stiffness kp carrying it
    settles tau / kp short of its target, so the target is moved by tau / kp. Evaluated
    on a scratch MjData at the plan (using the measured configuration instead feeds
    the roll back through J and destabilises a diagonal stance).
    """

    def __init__(self, model: mujoco.MjModel, plan: TrotPlan, vertical_only: bool = True) -> None:
        self.model = model
        self.plan = plan
        self.scratch = mujoco.MjData(model)
        self.act, self.qadr = actuator_and_qpos_indices(model)
        self.dofs = np.array([model.joint(n).dofadr[0] for n in JOINT_NAMES])
        self.sites = np.array([model.site(foot_site_name(leg)).id for leg in range(4)])
        self.root = model.joint(ROOT_JOINT).qposadr[0]
        self.kp = model.actuator_gainprm[self.act, 0].copy()
        self._jac = np.zeros((3, model.nv))
        self.axes = np.array([0.0, 0.0, 1.0]) if vertical_only else np.ones(3)

    def offsets_rad(self, t: float, q_plan: np.ndarray) -> np.ndarray:
        """Offsets (12,) [rad] to add to the planned joint angles q_plan at t."""
        m, d = self.model, self.scratch
        p, rot = self.plan.base_pose(t)
        d.qpos[self.root : self.root + 3] = p
        mujoco.mju_mat2Quat(d.qpos[self.root + 3 : self.root + 7], rot.ravel())
        d.qpos[self.qadr] = q_plan
        d.qvel[:] = 0.0
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_rne(m, d, 0, d.qfrc_bias)
        tau = d.qfrc_bias[self.dofs].copy()
        forces = self.plan.foot_forces_n(t) * self.axes
        for leg in range(4):
            if not np.any(forces[leg]):
                continue
            mujoco.mj_jacSite(m, d, self._jac, None, int(self.sites[leg]))
            cols = self.dofs[3 * leg : 3 * leg + 3]
            tau[3 * leg : 3 * leg + 3] -= self._jac[:, cols].T @ forces[leg]
        return tau / self.kp


def joint_targets(plan: TrotPlan, t: float, base_m: np.ndarray, gain: float) -> np.ndarray:
    """Joint targets of the plan at t; with gain > 0 the base target is raised by
    gain x (planned - measured base height), so the legs push the body back up to its
    planned height (the servos' sag under load; what the step traverse needs).

    Height only, by design: on point feet in a diagonal stance the ground forces act
    on the support line, so moving the body sideways or along x relative to the stance
    feet cannot move the CoM relative to that line (eq. 37: only gravity has a moment
    about it); it only rolls the body, and the base's measured horizontal deviation is
    itself mostly that roll. Horizontal feedback closed that loop and made the flat trot
    fall without any push (gain 0.5: at 5.72 s, see docs/controllers/quadruped_zmp3d.md).
    """
    if gain <= 0.0:
        return plan.joint_targets(t)
    p, rot = plan.base_pose(t)
    p_cmd = p.copy()
    p_cmd[2] += gain * (p[2] - float(base_m[2]))
    return whole_body_ik(p_cmd, rot, plan.foot_centres_m(t), plan.geometry)


class FeedForwardTrot:
    """Plays a `TrotPlan` back to the servos (paper 002's experiment).

    name: the controller name (the plan's CoG method, "zmp3d" or "zmp-ground").
    body_feedback_gain: beyond the paper, [0, 1] (0 = feed-forward): `joint_targets`.
    sag_compensation: add `SagCompensation` offsets to the targets (ours).
    After the plan's end the targets hold its last pose.
    """

    def __init__(
        self, plan: TrotPlan, body_feedback_gain: float = 0.0, sag_compensation: bool = False
    ) -> None:
        if not 0.0 <= body_feedback_gain <= 1.0:
            raise ValueError(f"body_feedback_gain must lie in [0, 1], got {body_feedback_gain}")
        self.plan = plan
        self.name = plan.method
        self.body_feedback_gain = body_feedback_gain
        self.sag_compensation = sag_compensation
        self._comp: SagCompensation | None = None
        self._t_plan = 0.0

    def plan_time_s(self, time_s: float) -> float:
        """The plan's time at simulated time `time_s` (held at the plan's end)."""
        return min(time_s, self.plan.timeline.duration_s)

    def reset(self, state: TrotState | None, model: mujoco.MjModel) -> StartPose:
        """Prepare for a run on `model`; the pose the world must start in (the plan's)."""
        self._comp = SagCompensation(model, self.plan) if self.sag_compensation else None
        self._t_plan = 0.0
        pos, rot = self.plan.base_pose(0.0)
        return StartPose(pos, rot, self.plan.joint_targets(0.0))

    def step(self, state: TrotState) -> np.ndarray:
        """The 12 joint targets [rad] for this tick (paper order, `JOINT_NAMES`)."""
        t_plan = self.plan_time_s(state.time_s)
        self._t_plan = t_plan
        q_cmd = joint_targets(self.plan, t_plan, state.base_position_m, self.body_feedback_gain)
        if self._comp is not None:
            q_cmd = q_cmd + self._comp.offsets_rad(t_plan, self.plan.joint_targets(t_plan))
        return q_cmd

    def telemetry(self) -> dict[str, float]:
        return {"plan_time_s": self._t_plan}
