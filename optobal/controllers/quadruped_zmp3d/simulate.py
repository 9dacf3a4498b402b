"""Feed-forward trot in MuJoCo: the plan's joint angles sent to the position servos
(the paper's experiment: "the path data ... are sent to the motors with feed-forward
controller"). Standalone until the shared World/runner exists.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from .params import BASE_BODY, JOINT_ROLES, ROOT_JOINT, foot_site_name, joint_name
from .scene import load_model
from .stability import diagonal_axis
from .trot import TrotPlan

#: A hook called before every physics step with (model, data, t): disturbances.
StepHook = Callable[[mujoco.MjModel, mujoco.MjData, float], None]

# A run has fallen when the base is this far below its planned height [m] (a fifth of
# the 0.7 m stance height) ...
FALL_DROP_M = 0.15
# ... or its attitude is this far from the planned one [rad] (about 29 degrees).
FALL_TILT_RAD = 0.5


@dataclass(frozen=True)
class TrotRun:
    """What a feed-forward run did, sampled every ``record_every`` physics steps.

    t_s: (N,); base_pos_m, planned_base_pos_m: (N, 3); tilt_rad: (N,) angle between
    actual and planned body z axes; moment_nm: (N,) tumbling moment of all bodies about
    the supporting diagonal (eq. 37 with the angular-momentum term, from the robot's
    total linear and angular momentum differenced over one physics step; 0 in
    four-support); moment_diagonal: (N,) 13 or 24 for the diagonal the moment is about
    (0 in four-support); terrain_under_base_m: (N,) terrain height below the base;
    touchdown_error_m: (n_landings, 3) landed minus planned foot centre at each planned
    touch-down; fell / reason; warnings: MuJoCo warning counts summed.
    """

    t_s: np.ndarray
    base_pos_m: np.ndarray
    planned_base_pos_m: np.ndarray
    tilt_rad: np.ndarray
    moment_nm: np.ndarray
    fell: bool
    reason: str
    warnings: int
    moment_diagonal: np.ndarray = field(default_factory=lambda: np.zeros(0))
    terrain_under_base_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    touchdown_error_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))


def actuator_and_qpos_indices(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Actuator ids and qpos addresses of the 12 leg joints in paper order, by name."""
    names = [joint_name(leg, role) for leg in range(4) for role in JOINT_ROLES]
    act = np.array([model.actuator(n).id for n in names])
    qadr = np.array([model.joint(n).qposadr[0] for n in names])
    return act, qadr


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
        names = [joint_name(leg, role) for leg in range(4) for role in JOINT_ROLES]
        self.dofs = np.array([model.joint(n).dofadr[0] for n in names])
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


def run_trot(
    plan: TrotPlan,
    model: mujoco.MjModel | None = None,
    extra_time_s: float = 0.5,
    record_every: int = 10,
    sag_compensation: bool = False,
    body_feedback_gain: float = 0.0,
    hook: StepHook | None = None,
) -> TrotRun:
    """Simulate the plan feed-forward; stop early when the robot falls.

    sag_compensation: add ``SagCompensation`` offsets to the joint targets.
    body_feedback_gain: beyond the paper (0 = off): the planned base *height* is
    shifted by gain x (planned - measured base height), i.e. the legs are commanded
    to lift the body back to its plan (``_targets``); a dimensionless gain in [0, 1].
    hook: called before every physics step (disturbances).
    """
    if not 0.0 <= body_feedback_gain <= 1.0:
        raise ValueError(f"body_feedback_gain must lie in [0, 1], got {body_feedback_gain}")
    model = model if model is not None else load_model(plan.terrain)
    data = mujoco.MjData(model)
    act, qadr = actuator_and_qpos_indices(model)
    sites = np.array([model.site(foot_site_name(leg)).id for leg in range(4)])
    root = model.joint(ROOT_JOINT).qposadr[0]
    base = model.body(BASE_BODY).id
    pos0, rot0 = plan.base_pose(0.0)
    data.qpos[root : root + 3] = pos0
    mujoco.mju_mat2Quat(data.qpos[root + 3 : root + 7], rot0.ravel())
    q0 = plan.joint_targets(0.0)
    data.qpos[qadr] = q0
    data.ctrl[act] = q0
    mujoco.mj_forward(model, data)
    mass = float(model.body_subtreemass[base])
    g = -float(model.opt.gravity[2])
    dt = float(model.opt.timestep)
    tl = plan.timeline
    duration = tl.duration_s + extra_time_s
    n_steps = int(round(duration / dt))
    # Planned touch-downs: (physics step index, leg, step k).
    landings = {
        int(round((tl.step_start_s(k) + tl.step_time_s) / dt)): (k, pair)
        for k, pair in enumerate(plan.footsteps.swing_pairs, start=1)
    }
    rec: dict[str, list] = {k: [] for k in ("t", "p", "pp", "tilt", "m", "diag", "zt")}
    touchdown: list[np.ndarray] = []
    fell, reason = False, ""
    prev_v = prev_h = None
    comp = SagCompensation(model, plan) if sag_compensation else None
    for i in range(n_steps):
        t = float(data.time)
        t_plan = min(t, tl.duration_s)
        if hook is not None:
            hook(model, data, t)
        q_cmd = _targets(plan, t_plan, data.xpos[base], body_feedback_gain)
        if comp is not None:
            q_cmd = q_cmd + comp.offsets_rad(t_plan, plan.joint_targets(t_plan))
        data.ctrl[act] = q_cmd
        mujoco.mj_step(model, data)
        if i + 1 in landings:
            k, pair = landings[i + 1]
            planned = plan.foot_centres_m(tl.step_start_s(k) + tl.step_time_s - 1e-9)
            for leg in pair:
                touchdown.append(data.site_xpos[sites[leg]] - planned[leg])
        # Total momentum of the robot (subtree of the base) for eq. 37.
        mujoco.mj_subtreeVel(model, data)
        v = data.subtree_linvel[base].copy()
        h_c = data.subtree_angmom[base].copy()
        acc = None if prev_v is None else (v - prev_v) / dt
        h_dot = None if prev_h is None else (h_c - prev_h) / dt
        prev_v, prev_h = v, h_c
        if i % record_every:
            continue
        p_plan, rot_plan = plan.base_pose(t_plan)
        p = data.xpos[base].copy()
        z_axis = data.xmat[base].reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(z_axis @ rot_plan[:, 2], -1.0, 1.0)))
        feet, stance = plan.foot_contacts_m(t_plan)
        moment, diag = 0.0, 0
        if stance.sum() == 2 and acc is not None and h_dot is not None:
            a_leg, b_leg = np.flatnonzero(stance)
            e = diagonal_axis(feet[a_leg], feet[b_leg])
            com = data.subtree_com[base]
            f = mass * (np.array([0.0, 0.0, -g]) - acc)
            moment = float(e @ (np.cross(com - feet[a_leg], f) - h_dot))
            diag = 13 if (a_leg, b_leg) == (0, 2) else 24
        rec["t"].append(t)
        rec["p"].append(p)
        rec["pp"].append(p_plan)
        rec["tilt"].append(tilt)
        rec["m"].append(moment)
        rec["diag"].append(diag)
        rec["zt"].append(float(plan.terrain.height(p[0], p[1])))
        if not np.all(np.isfinite(data.qpos)):
            fell, reason = True, f"non-finite state at t = {t:.3f} s"
            break
        if p_plan[2] - p[2] > FALL_DROP_M:
            fell, reason = True, f"base dropped {p_plan[2] - p[2]:.3f} m at t = {t:.3f} s"
            break
        if tilt > FALL_TILT_RAD:
            fell, reason = True, f"base tilted {tilt:.3f} rad at t = {t:.3f} s"
            break
    warnings = int(sum(w.number for w in data.warning))
    return TrotRun(
        np.array(rec["t"]),
        np.array(rec["p"]).reshape(-1, 3),
        np.array(rec["pp"]).reshape(-1, 3),
        np.array(rec["tilt"]),
        np.array(rec["m"]),
        fell,
        reason,
        warnings,
        np.array(rec["diag"], dtype=int),
        np.array(rec["zt"]),
        np.array(touchdown).reshape(-1, 3),
    )


def _targets(plan: TrotPlan, t: float, base_m: np.ndarray, gain: float) -> np.ndarray:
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
    from .kinematics import whole_body_ik

    p, rot = plan.base_pose(t)
    p_cmd = p.copy()
    p_cmd[2] += gain * (p[2] - float(base_m[2]))
    return whole_body_ik(p_cmd, rot, plan.foot_centres_m(t), plan.geometry)
