"""Tumbling moments of a trot plan about its supporting diagonals (paper 002, eq. 37).

Two readings of the same plan:
- ``point_mass_moments``: the planner's model (all mass in the CoG, massless legs);
  zero by construction for the 3D-ZMP method (Fig. 10(d));
- ``multibody_moments``: the 18-DoF robot moving exactly as planned (kinematic replay
  through MuJoCo, no contact, no servo): eq. 37 in full, with every link's mass and
  the angular momentum, from the robot's total momentum: M_ij = e_ij . [(c - P_i) x
  m (g_vec - c'') - H_c'], c the whole-body CoM, H_c the angular momentum about it.
  This is what the paper plots in Fig. 12-13 and tabulates in Table 2.

Also the roll adjustment of Table 2 (method 3): per-step roll amplitudes chosen to
minimise the multibody moment.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from scipy.optimize import minimize_scalar

from optobal.robots.quadruped_zmp3d import BASE_BODY, ROOT_JOINT

from .params import DIAGONAL_13
from .scene import actuator_and_qpos_indices, load_model
from .stability import diagonal_axis, point_mass_tumbling_moment
from .trot import TrotPlan, plan_trot

#: Sample time of the kinematic replay [s]; accelerations are central differences.
REPLAY_DT_S = 0.005
#: Roll amplitudes searched by the roll adjustment [rad] (about +-11 degrees).
ROLL_BOUND_RAD = 0.2


class DiagonalMoments(NamedTuple):
    """t_s: (N,); m13_nm, m24_nm: (N,) moment about diagonal 1-3 / 2-4 while it
    supports, NaN otherwise (paper Fig. 12 plots each only in its stance)."""

    t_s: np.ndarray
    m13_nm: np.ndarray
    m24_nm: np.ndarray

    def stats(self) -> dict[str, float]:
        """Table 2's columns: std, mean and max |.| of M13 and M24 over their stances."""
        out: dict[str, float] = {}
        for name, m in (("m13", self.m13_nm), ("m24", self.m24_nm)):
            v = m[np.isfinite(m)]
            if v.size == 0:
                v = np.zeros(1)
            out[f"{name}_std_nm"] = float(np.std(v))
            out[f"{name}_mean_nm"] = float(np.mean(v))
            out[f"{name}_max_abs_nm"] = float(np.max(np.abs(v)))
            out[f"{name}_rms_nm"] = float(np.sqrt(np.mean(v * v)))
        return out


def _split(plan: TrotPlan, t: np.ndarray, moment: np.ndarray) -> DiagonalMoments:
    m13 = np.full(t.size, np.nan)
    m24 = np.full(t.size, np.nan)
    for i, ti in enumerate(t):
        _, stance = plan.foot_contacts_m(float(ti))
        if stance.sum() != 2 or not np.isfinite(moment[i]):
            continue
        if tuple(np.flatnonzero(stance)) == DIAGONAL_13:
            m13[i] = moment[i]
        else:
            m24[i] = moment[i]
    return DiagonalMoments(t, m13, m24)


def _support(plan: TrotPlan, t: float) -> tuple[np.ndarray, np.ndarray] | None:
    feet, stance = plan.foot_contacts_m(t)
    if stance.sum() != 2:
        return None
    a, b = np.flatnonzero(stance)
    return feet[a], feet[b]


def point_mass_moments(plan: TrotPlan, dt_s: float = REPLAY_DT_S) -> DiagonalMoments:
    """Eq. 37 for the planner's point mass (massless legs) along the plan."""
    t = np.arange(0.0, plan.timeline.duration_s, dt_s)
    m = np.full(t.size, np.nan)
    mass = plan.geometry.total_mass_kg
    for i, ti in enumerate(t):
        sup = _support(plan, float(ti))
        if sup is None:
            continue
        c, _, a = plan.cog.state_at(float(ti))
        m[i] = float(point_mass_tumbling_moment(c, a, mass, *sup, plan.gait.gravity_m_s2))
    return _split(plan, t, m)


def multibody_moments(
    plan: TrotPlan, model: mujoco.MjModel | None = None, dt_s: float = REPLAY_DT_S
) -> DiagonalMoments:
    """Eq. 37 for the whole robot moving exactly as planned (see module docstring)."""
    t = np.arange(0.0, plan.timeline.duration_s, dt_s)
    return _split(plan, t, _multibody(plan, t, model))


def _multibody(plan: TrotPlan, t: np.ndarray, model: mujoco.MjModel | None) -> np.ndarray:
    model = model if model is not None else load_model("flat")
    data = mujoco.MjData(model)
    _, qadr = actuator_and_qpos_indices(model)
    root = model.joint(ROOT_JOINT).qposadr[0]
    base = model.body(BASE_BODY).id
    mass = float(model.body_subtreemass[base])
    g = plan.gait.gravity_m_s2
    n = t.size
    qpos = np.zeros((n, model.nq))
    for i, ti in enumerate(t):
        p, rot = plan.base_pose(float(ti))
        qpos[i, root : root + 3] = p
        mujoco.mju_mat2Quat(qpos[i, root + 3 : root + 7], rot.ravel())
        qpos[i, qadr] = plan.joint_targets(float(ti))
    com = np.zeros((n, 3))
    lin = np.zeros((n, 3))
    ang = np.zeros((n, 3))
    dt = float(t[1] - t[0]) if n > 1 else REPLAY_DT_S
    for i in range(n):
        j0, j1 = max(i - 1, 0), min(i + 1, n - 1)
        data.qpos[:] = qpos[i]
        mujoco.mj_differentiatePos(model, data.qvel, (j1 - j0) * dt, qpos[j0], qpos[j1])
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_comVel(model, data)
        mujoco.mj_subtreeVel(model, data)
        com[i] = data.subtree_com[base]
        lin[i] = data.subtree_linvel[base]
        ang[i] = data.subtree_angmom[base]
    acc = np.gradient(lin, dt, axis=0)
    h_dot = np.gradient(ang, dt, axis=0)
    out = np.full(n, np.nan)
    for i, ti in enumerate(t):
        sup = _support(plan, float(ti))
        if sup is None:
            continue
        e = diagonal_axis(*sup)
        f = mass * (np.array([0.0, 0.0, -g]) - acc[i])
        out[i] = float(e @ (np.cross(com[i] - sup[0], f) - h_dot[i]))
    return out


def roll_adjustment(
    plan: TrotPlan, model: mujoco.MjModel | None = None, dt_s: float = REPLAY_DT_S
) -> tuple[float, ...]:
    """Table 2 method 3: per-step roll amplitudes [rad] (``TrotPlan.roll_rad``) that
    minimise the sum of squared multibody moments over each step, one bounded scalar
    search per step (the paper states an optimisation problem without giving it;
    each step's roll vanishes at its switching times, so the steps decouple)."""
    model = model if model is not None else load_model("flat")
    tl = plan.timeline
    rolls: list[float] = []
    for k in range(1, plan.footsteps.n_steps + 1):
        t0 = tl.step_start_s(k)
        grid = np.arange(0.0, tl.duration_s, dt_s)  # the grid of multibody_moments
        ts = grid[(grid >= t0 - 2 * dt_s) & (grid <= t0 + tl.step_time_s + 2 * dt_s)]

        def cost(r: float, k: int = k, ts: np.ndarray = ts) -> float:
            rr = list(rolls) + [r] + [0.0] * (plan.footsteps.n_steps - k)
            trial = plan._replace_roll(tuple(rr))
            m = _multibody(trial, ts, model)
            return float(np.nansum(m * m))

        res = minimize_scalar(
            cost, bounds=(-ROLL_BOUND_RAD, ROLL_BOUND_RAD), method="bounded",
            options={"xatol": 1e-3},
        )  # fmt: skip
        rolls.append(float(res.x) if res.fun < cost(0.0) else 0.0)
    return tuple(rolls)


def plan_with_roll_adjustment(plan: TrotPlan) -> TrotPlan:
    """The plan re-planned with ``roll_adjustment``'s rolls (kinematics re-checked)."""
    rolls = roll_adjustment(plan)
    return plan_trot(
        plan.terrain, plan.geometry, plan.gait, plan.footsteps, method=plan.method,
        roll_rad=rolls,
    )  # fmt: skip
