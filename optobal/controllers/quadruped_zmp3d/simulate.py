"""Feed-forward trot in MuJoCo: the plan's joint angles sent to the position servos
(the paper's experiment: "the path data ... are sent to the motors with feed-forward
controller"). Standalone until the shared World/runner exists.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .params import BASE_BODY, JOINT_ROLES, ROOT_JOINT, joint_name
from .scene import load_model
from .stability import tumbling_moment
from .trot import TrotPlan

# A run has fallen when the base is this far below its planned height [m] (a fifth of
# the 0.7 m stance height) ...
FALL_DROP_M = 0.15
# ... or its attitude is this far from the planned one [rad] (about 29 degrees).
FALL_TILT_RAD = 0.5


@dataclass(frozen=True)
class TrotRun:
    """What a feed-forward run did. t_s: (N,); base_pos_m, planned_base_pos_m: (N, 3);
    tilt_rad: (N,) angle between actual and planned body z axes; moment_nm: (N,)
    tumbling moment of all bodies about the supporting diagonal (eq. 37 without
    angular momentum; 0 in four-support); fell: whether a fall criterion fired;
    reason: which; warnings: MuJoCo warning counts summed."""

    t_s: np.ndarray
    base_pos_m: np.ndarray
    planned_base_pos_m: np.ndarray
    tilt_rad: np.ndarray
    moment_nm: np.ndarray
    fell: bool
    reason: str
    warnings: int


def actuator_and_qpos_indices(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Actuator ids and qpos addresses of the 12 leg joints in paper order, by name."""
    names = [joint_name(leg, role) for leg in range(4) for role in JOINT_ROLES]
    act = np.array([model.actuator(n).id for n in names])
    qadr = np.array([model.joint(n).qposadr[0] for n in names])
    return act, qadr


def run_trot(
    plan: TrotPlan,
    model: mujoco.MjModel | None = None,
    extra_time_s: float = 0.5,
    record_every: int = 10,
) -> TrotRun:
    """Simulate the plan open loop; stop early when the robot falls."""
    model = model if model is not None else load_model(plan.terrain)
    data = mujoco.MjData(model)
    act, qadr = actuator_and_qpos_indices(model)
    root = model.joint(ROOT_JOINT).qposadr[0]
    base = model.body(BASE_BODY).id
    pos0, rot0 = plan.base_pose(0.0)
    data.qpos[root : root + 3] = pos0
    mujoco.mju_mat2Quat(data.qpos[root + 3 : root + 7], rot0.ravel())
    q0 = plan.joint_targets(0.0)
    data.qpos[qadr] = q0
    data.ctrl[act] = q0
    mujoco.mj_forward(model, data)
    body_ids = np.arange(1, model.nbody)
    masses = model.body_mass[body_ids]
    duration = plan.timeline.duration_s + extra_time_s
    n_steps = int(round(duration / model.opt.timestep))
    rec_t, rec_p, rec_pp, rec_tilt, rec_m = [], [], [], [], []
    fell, reason = False, ""
    prev_vel = np.zeros((body_ids.size, 3))
    for i in range(n_steps):
        t = data.time
        t_plan = min(t, plan.timeline.duration_s)
        data.ctrl[act] = plan.joint_targets(t_plan)
        mujoco.mj_step(model, data)
        # CoM velocities of every body, for the tumbling moment by finite differences.
        vel = np.zeros((body_ids.size, 3))
        for j, b in enumerate(body_ids):
            res = np.zeros(6)
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, b, res, 0)
            vel[j] = res[3:]
        acc = (vel - prev_vel) / model.opt.timestep
        prev_vel = vel
        if i % record_every:
            continue
        p_plan, rot_plan = plan.base_pose(t_plan)
        p = data.xpos[base].copy()
        z_axis = data.xmat[base].reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(z_axis @ rot_plan[:, 2], -1.0, 1.0)))
        feet, stance = plan.foot_contacts_m(t_plan)
        moment = 0.0
        if stance.sum() == 2 and i > 0:
            a_leg, b_leg = np.flatnonzero(stance)
            moment = float(
                tumbling_moment(
                    data.xipos[body_ids],
                    acc,
                    masses,
                    feet[a_leg],
                    feet[b_leg],
                    -model.opt.gravity[2],
                )
            )
        rec_t.append(t)
        rec_p.append(p)
        rec_pp.append(p_plan)
        rec_tilt.append(tilt)
        rec_m.append(moment)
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
        np.array(rec_t),
        np.array(rec_p),
        np.array(rec_pp),
        np.array(rec_tilt),
        np.array(rec_m),
        fell,
        reason,
        warnings,
    )
